// Camera trajectories and how wrong they are: the TUM RGB-D benchmark's text format
// (`timestamp tx ty tz qx qy qz qw`, Sturm et al., IROS 2012), the absolute trajectory
// error (ATE: RMSE of the positions after the rigid motion that best aligns the estimate
// to the reference, Horn/Umeyama through Eigen::umeyama) and the relative pose error per
// metre of travelled path (RPE: the drift over segments of a fixed reference path length,
// as in the KITTI odometry benchmark). Used to score the visual odometry of section V-2.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace harmex::sense {

/// One pose of a trajectory: T_world_camera maps camera points into the world.
struct StampedPose {
  double timestamp_s = 0.0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

/// Poses in time order (timestamps strictly increasing where the utilities require it).
using Trajectory = std::vector<StampedPose>;

/// Writes one line per pose, `timestamp tx ty tz qx qy qz qw` (seconds, metres, unit
/// quaternion with qw >= 0), full double precision. Throws IoError if the stream fails.
void write_tum(std::ostream& out, const Trajectory& trajectory);
/// Same, to a file (its folder is not created). Throws IoError naming the file.
void write_tum(const std::string& path, const Trajectory& trajectory);

/// Reads TUM lines; blank lines and lines starting with '#' are skipped. The quaternion is
/// normalised (a norm more than 1% off 1, or a non-finite number, is an error). Throws
/// ParseError "name:line: what was expected".
Trajectory read_tum(std::istream& in, const std::string& name = "<stream>");
/// Same, from a file. Throws IoError if it cannot be opened.
Trajectory read_tum(const std::string& path);

/// Sum of the distances between consecutive positions.
double path_length_m(const Trajectory& trajectory);

/// Pairs (estimate index, reference index) of poses whose timestamps are closest, at most
/// max_time_difference_s apart, each reference pose used once. Throws InvalidArgument if
/// either trajectory's timestamps do not strictly increase, or max_time_difference_s < 0.
std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& estimate,
                                                           const Trajectory& reference,
                                                           double max_time_difference_s);

enum class TrajectoryErrorStatus {
  kOk,
  kTooFewPairs,   ///< fewer associated poses than the error needs (3 for the ATE, 2 for RPE)
  kPathTooShort,  ///< RPE only: the reference path is shorter than one segment
};

const char* to_string(TrajectoryErrorStatus status);

struct AteParams {
  double max_time_difference_s = 0.005;  ///< association window (>= 0)
  /// Also fit a scale (Sim(3), for monocular estimates); stereo VO has metric scale, so
  /// the default is the rigid (SE(3)) alignment.
  bool with_scale = false;
  /// Skip the alignment: compare the positions as they are (both in one world frame).
  bool align = true;

  void validate() const;
};

struct AteResult {
  TrajectoryErrorStatus status = TrajectoryErrorStatus::kTooFewPairs;
  std::size_t pairs = 0;
  double rmse_m = 0.0;
  double mean_m = 0.0;
  double median_m = 0.0;
  double max_m = 0.0;
  /// The alignment applied to the estimate: p_ref ~ T_reference_estimate * p_est (with the
  /// scale folded into its linear part when with_scale).
  Eigen::Affine3d T_reference_estimate = Eigen::Affine3d::Identity();
  double scale = 1.0;
  std::string message;
};

/// ATE: sqrt(mean_i |p_ref,i - T p_est,i|^2) over the associated pairs, T the least-squares
/// rigid (or similarity) motion (Umeyama, PAMI 1991). Throws InvalidArgument as associate().
AteResult absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                    const AteParams& params = {});

struct RpeParams {
  /// Segment length along the reference path (> 0): each associated pose i is compared
  /// with the first later one at least this far along the path.
  double segment_length_m = 1.0;
  double max_time_difference_s = 0.005;

  void validate() const;
};

struct RpeResult {
  TrajectoryErrorStatus status = TrajectoryErrorStatus::kTooFewPairs;
  std::size_t segments = 0;
  /// Translational drift |t(E)| / L per segment, E = (Tr_i^-1 Tr_j)^-1 (Te_i^-1 Te_j), L the
  /// reference path length of the segment: metres of error per metre travelled.
  double translation_rmse_per_m = 0.0;
  double translation_mean_per_m = 0.0;
  /// Rotational drift angle(E) / L, degrees per metre.
  double rotation_rmse_deg_per_m = 0.0;
  double rotation_mean_deg_per_m = 0.0;
  std::string message;
};

/// RPE per metre (no alignment needed: it compares relative motions). Throws
/// InvalidArgument as associate().
RpeResult relative_pose_error(const Trajectory& estimate, const Trajectory& reference,
                              const RpeParams& params = {});

}  // namespace harmex::sense
