// Rectification of a raw calibrated stereo pair (pinhole intrinsics, radial-tangential
// distortion, extrinsics) into the rectified model of stereo_rig.hpp, with OpenCV's
// cv::stereoRectify and cv::initUndistortRectifyMap; and the loader for the EuRoC MAV
// data set's per-camera sensor.yaml (written by OpenCV's FileStorage, read with yaml-cpp).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "harmex/sense/stereo_rig.hpp"

namespace harmex::sense {

/// One raw camera: pinhole intrinsics, radial-tangential distortion (OpenCV's k1, k2, p1,
/// p2) and its pose in a common body frame.
struct CameraCalibration {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  std::array<double, 4> distortion{};  ///< k1, k2, p1, p2
  /// Maps points in this camera's optical frame into the body frame (EuRoC's T_BS).
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

struct StereoCalibration {
  CameraCalibration left;
  CameraCalibration right;

  /// Maps left-camera points into the right camera's frame: x_r = R x_l + t.
  Eigen::Isometry3d T_right_left() const;
  /// Throws InvalidArgument for an invalid camera, different image sizes or a zero baseline.
  void validate() const;
};

/// Reads one EuRoC `sensor.yaml` (camera_model pinhole, distortion_model
/// radial-tangential, intrinsics [fu fv cu cv], resolution [w h], T_BS 4x4 row-major).
/// Throws IoError for a missing file, ParseError naming the field for bad content.
CameraCalibration load_euroc_camera(const std::string& sensor_yaml);
/// Both cameras; left = cam0, right = cam1 in EuRoC.
StereoCalibration load_euroc_stereo(const std::string& left_yaml, const std::string& right_yaml);
/// `dir`/cam0/sensor.yaml and `dir`/cam1/sensor.yaml.
StereoCalibration load_euroc_stereo_dir(const std::string& dir);

struct RectifyParams {
  /// cv::stereoRectify's free scaling: 0 keeps only valid pixels (no black borders),
  /// 1 keeps every source pixel.
  double alpha = 0.0;
  void validate() const;
};

/// Precomputes the rectification maps of a calibrated pair; rectify() then costs two
/// cv::remap calls. The rectified images have the raw images' size.
class StereoRectifier {
 public:
  /// Throws InvalidArgument for an invalid calibration or parameters.
  explicit StereoRectifier(const StereoCalibration& calib, const RectifyParams& params = {});

  /// Undistorts and rectifies a raw pair (sizes must match the calibration). Throws
  /// InvalidArgument for empty or wrongly sized images.
  void rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, cv::Mat& left,
               cv::Mat& right) const;

  /// The rectified rig (shared intrinsics, baseline): what disparity_to_depth needs.
  const StereoRig& rig() const { return rig_; }
  cv::Size size() const { return size_; }
  /// Maps points in the rectified left camera's frame into the raw left camera's frame
  /// (a pure rotation): compose with T_body_camera to place depths in the body frame.
  const Eigen::Isometry3d& T_left_rectified() const { return T_left_rect_; }

 private:
  cv::Mat map_left_x_, map_left_y_, map_right_x_, map_right_y_;
  StereoRig rig_;
  cv::Size size_;
  Eigen::Isometry3d T_left_rect_ = Eigen::Isometry3d::Identity();
};

}  // namespace harmex::sense
