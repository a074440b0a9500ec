// Private: the stereo features of one frame, step 1 of the visual odometry (section V-2):
// ORB features (OpenCV) in the left and right rectified images, matched along the rows
// (row tolerance, disparity range, Hamming threshold, ratio test against another corner),
// the right position refined to sub-pixel by SAD along the row, and triangulated.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "harmex/sense/stereo_rig.hpp"
#include "harmex/sense/visual_odometry.hpp"

namespace harmex::sense::detail {

constexpr int kDescriptorBytes = 32;  // ORB: 256 bits
// A second-best match closer than this to the best one is the same corner found at another
// pyramid level, not a rival: it must not fail the ratio test.
constexpr double kSameCornerPx = 3.0;

// A left feature matched in the right image and triangulated (left camera optical frame).
struct StereoFeature {
  cv::Point2f left;  // level-0 pixel coordinates
  double u_right = 0.0;
  double sigma_px = 1.0;  // position uncertainty: the pyramid scale of its level
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();
};

struct FrameFeatures {
  int keypoints = 0;  // ORB features detected in the left image
  std::vector<StereoFeature> features;
  cv::Mat descriptors;  // row i describes features[i]
};

/// The image as 8-bit grey (`which` names it in the errors). Throws InvalidArgument for an
/// empty image or one that is not 8-bit grey or BGR.
cv::Mat to_grey(const cv::Mat& image, const char* which);

/// Extracts the stereo features of rectified grey pairs with the rig's geometry and the
/// feature and left-right matching parameters of VoParams.
class StereoFeatureExtractor {
 public:
  StereoFeatureExtractor(const StereoRig& rig, const VoParams& params);

  FrameFeatures extract(const cv::Mat& left, const cv::Mat& right) const;

 private:
  StereoRig rig_;
  VoParams params_;
  cv::Ptr<cv::ORB> orb_;
};

}  // namespace harmex::sense::detail
