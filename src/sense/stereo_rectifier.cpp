#include "harmex/sense/stereo_rectifier.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "harmex/core/error.hpp"

namespace harmex::sense {

namespace {

std::vector<double> read_numbers(const YAML::Node& node, const std::string& file,
                                 const std::string& field, std::size_t count) {
  if (!node || !node.IsSequence()) {
    throw ParseError(file + ": field '" + field + "' is missing or not a list");
  }
  std::vector<double> v;
  for (const YAML::Node& item : node) {
    double x = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, x)) {
      throw ParseError(file + ": field '" + field + "' must hold numbers");
    }
    v.push_back(x);
  }
  if (v.size() != count) {
    throw ParseError(file + ": field '" + field + "' must have " + std::to_string(count) +
                     " numbers, got " + std::to_string(v.size()));
  }
  return v;
}

std::string read_string(const YAML::Node& node, const std::string& file, const std::string& field) {
  if (!node || !node.IsScalar()) {
    throw ParseError(file + ": field '" + field + "' is missing or not a string");
  }
  return node.Scalar();
}

/// The file's text without OpenCV's "%YAML:1.0" first line (EuRoC's sensor.yaml files are
/// written by OpenCV's FileStorage; the line is not a YAML directive yaml-cpp accepts).
std::string calibration_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  if (s.rfind("%YAML:", 0) == 0) {
    const std::size_t eol = s.find('\n');
    s.erase(0, eol == std::string::npos ? s.size() : eol + 1);
  }
  return s;
}

cv::Mat camera_matrix(const CameraCalibration& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}

cv::Mat distortion(const CameraCalibration& c) {
  return (cv::Mat_<double>(1, 4) << c.distortion[0], c.distortion[1], c.distortion[2],
          c.distortion[3]);
}

}  // namespace

void CameraCalibration::validate() const {
  if (width <= 0 || height <= 0) {
    throw InvalidArgument("camera calibration: width and height must be positive");
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(fx) || !positive(fy) || !std::isfinite(cx) || !std::isfinite(cy)) {
    throw InvalidArgument("camera calibration: fx, fy must be positive, cx, cy finite");
  }
  for (double d : distortion) {
    if (!std::isfinite(d)) throw InvalidArgument("camera calibration: distortion not finite");
  }
  const Eigen::Matrix3d r = T_body_camera.linear();
  if (!T_body_camera.matrix().allFinite() ||
      !(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-4) ||
      std::abs(r.determinant() - 1.0) > 1e-4) {
    throw InvalidArgument("camera calibration: T_body_camera is not a rigid transform");
  }
}

Eigen::Isometry3d StereoCalibration::T_right_left() const {
  return right.T_body_camera.inverse() * left.T_body_camera;
}

void StereoCalibration::validate() const {
  left.validate();
  right.validate();
  if (left.width != right.width || left.height != right.height) {
    throw InvalidArgument("stereo calibration: left and right image sizes differ");
  }
  if (T_right_left().translation().norm() < 1e-6) {
    throw InvalidArgument("stereo calibration: the cameras have no baseline");
  }
}

namespace {

/// An image side as a whole number of pixels in [1, kMaxImageSide] (a double outside int's
/// range must not reach the cast).
constexpr int kMaxImageSide = 1 << 15;

constexpr std::uintmax_t kMaxCalibrationBytes = 1 << 16;

int image_side(double v, const std::string& file, const char* what) {
  if (!(v >= 1.0 && v <= kMaxImageSide && v == std::floor(v))) {
    std::ostringstream message;
    message << file << ": field 'resolution' must be [width, height] in whole pixels in [1, "
            << kMaxImageSide << "], got " << what << " " << v;
    throw ParseError(message.str());
  }
  return static_cast<int>(v);
}

CameraCalibration read_euroc_camera(const std::string& path) {
  const YAML::Node fs = YAML::Load(calibration_text(path));
  if (!fs.IsMap()) throw ParseError(path + ": not a YAML map of calibration fields");
  const std::string model = read_string(fs["camera_model"], path, "camera_model");
  if (model != "pinhole") {
    throw ParseError(path + ": camera_model must be 'pinhole', got '" + model + "'");
  }
  const std::string dist = read_string(fs["distortion_model"], path, "distortion_model");
  if (dist != "radial-tangential") {
    throw ParseError(path + ": distortion_model must be 'radial-tangential', got '" + dist + "'");
  }
  CameraCalibration c;
  const auto res = read_numbers(fs["resolution"], path, "resolution", 2);
  c.width = image_side(res[0], path, "width");
  c.height = image_side(res[1], path, "height");
  const auto k = read_numbers(fs["intrinsics"], path, "intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const auto d = read_numbers(fs["distortion_coefficients"], path, "distortion_coefficients", 4);
  for (int i = 0; i < 4; ++i) c.distortion[i] = d[i];
  const YAML::Node t = fs["T_BS"];
  if (!t || !t.IsMap()) throw ParseError(path + ": field 'T_BS' is missing");
  const auto rows = read_numbers(t["data"], path, "T_BS.data", 16);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int col = 0; col < 4; ++col) m(r, col) = rows[4 * r + col];
  }
  c.T_body_camera.matrix() = m;
  try {
    c.validate();
  } catch (const InvalidArgument& e) {
    throw ParseError(path + ": " + e.what());
  }
  return c;
}

}  // namespace

CameraCalibration load_euroc_camera(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path + ": no such file");
  // A sensor.yaml is under 1 kB; a cap keeps a hostile file's size (and nesting) small.
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kMaxCalibrationBytes) {
    throw ParseError(path + ": " +
                     (ec ? std::string("cannot read its size") : std::to_string(bytes) + " bytes") +
                     ", more than a camera's sensor.yaml (at most " +
                     std::to_string(kMaxCalibrationBytes) + " bytes)");
  }
  // yaml-cpp, not OpenCV's FileStorage: OpenCV's parser hung on an 851-byte file (found by
  // fuzz/fuzz_euroc_calib, tests/data/fuzz_regressions) and threw std::length_error on
  // others. yaml-cpp's errors are YAML::Exception; a bad conversion is one too.
  try {
    return read_euroc_camera(path);
  } catch (const Error&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ParseError(path + ": not a readable YAML file (" + e.what() + ")");
  } catch (const std::exception& e) {
    throw ParseError(path + ": not a readable YAML file (" + e.what() + ")");
  }
}

StereoCalibration load_euroc_stereo(const std::string& left_yaml, const std::string& right_yaml) {
  StereoCalibration s{load_euroc_camera(left_yaml), load_euroc_camera(right_yaml)};
  s.validate();
  return s;
}

StereoCalibration load_euroc_stereo_dir(const std::string& dir) {
  const std::filesystem::path d(dir);
  return load_euroc_stereo((d / "cam0" / "sensor.yaml").string(),
                           (d / "cam1" / "sensor.yaml").string());
}

void RectifyParams::validate() const {
  if (!(alpha == -1.0 || (alpha >= 0.0 && alpha <= 1.0))) {
    throw InvalidArgument("rectify: alpha must be in [0, 1] (or -1 for OpenCV's default)");
  }
}

StereoRectifier::StereoRectifier(const StereoCalibration& calib, const RectifyParams& params) {
  calib.validate();
  params.validate();
  size_ = cv::Size(calib.left.width, calib.left.height);
  const Eigen::Isometry3d t_rl = calib.T_right_left();
  cv::Mat r(3, 3, CV_64F), t(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.at<double>(i, j) = t_rl.linear()(i, j);
    t.at<double>(i) = t_rl.translation()(i);
  }
  const cv::Mat k1 = camera_matrix(calib.left), k2 = camera_matrix(calib.right);
  const cv::Mat d1 = distortion(calib.left), d2 = distortion(calib.right);
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(k1, d1, k2, d2, size_, r, t, r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY,
                    params.alpha, size_);
  cv::initUndistortRectifyMap(k1, d1, r1, p1, size_, CV_32FC1, map_left_x_, map_left_y_);
  cv::initUndistortRectifyMap(k2, d2, r2, p2, size_, CV_32FC1, map_right_x_, map_right_y_);
  // P2 = [f 0 cx -f*b; ...]: the right camera sits b along the rectified left +x axis.
  rig_.fx = p1.at<double>(0, 0);
  rig_.fy = p1.at<double>(1, 1);
  rig_.cx = p1.at<double>(0, 2);
  rig_.cy = p1.at<double>(1, 2);
  rig_.baseline_m = -p2.at<double>(0, 3) / p2.at<double>(0, 0);
  if (!(rig_.baseline_m > 0.0)) {
    throw InvalidArgument(
        "rectify: the right camera is not to the right of the left one (swap the cameras)");
  }
  rig_.validate();
  // R1 rotates raw-left points into the rectified-left frame.
  Eigen::Matrix3d rect_from_left;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rect_from_left(i, j) = r1.at<double>(i, j);
  }
  T_left_rect_ = Eigen::Isometry3d::Identity();
  T_left_rect_.linear() = rect_from_left.transpose();
}

void StereoRectifier::rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, cv::Mat& left,
                              cv::Mat& right) const {
  if (left_raw.empty() || right_raw.empty()) {
    throw InvalidArgument("rectify: left or right image is empty");
  }
  if (left_raw.size() != size_ || right_raw.size() != size_) {
    throw InvalidArgument("rectify: images must be " + std::to_string(size_.width) + "x" +
                          std::to_string(size_.height) + " as calibrated, got " +
                          std::to_string(left_raw.cols) + "x" + std::to_string(left_raw.rows) +
                          " and " + std::to_string(right_raw.cols) + "x" +
                          std::to_string(right_raw.rows));
  }
  cv::remap(left_raw, left, map_left_x_, map_left_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right_raw, right, map_right_x_, map_right_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

}  // namespace harmex::sense
