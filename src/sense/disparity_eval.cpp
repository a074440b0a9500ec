#include "harmex/sense/disparity_eval.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "harmex/core/error.hpp"

namespace harmex::sense {

double DisparityErrors::bad_dense_pct() const {
  return evaluated > 0 ? 100.0 * static_cast<double>(bad + (evaluated - valid)) / evaluated : 0.0;
}
double DisparityErrors::bad_sparse_pct() const {
  return valid > 0 ? 100.0 * static_cast<double>(bad) / valid : 0.0;
}
double DisparityErrors::density_pct() const {
  return evaluated > 0 ? 100.0 * static_cast<double>(valid) / evaluated : 0.0;
}

DisparityErrors evaluate_disparity(const cv::Mat& disparity, const cv::Mat& gt_px,
                                   const cv::Mat& mask, double bad_threshold_px) {
  if (disparity.type() != CV_32FC1 || gt_px.type() != CV_32FC1) {
    throw InvalidArgument("evaluate_disparity: disparity and ground truth must be CV_32FC1");
  }
  if (disparity.size() != gt_px.size()) {
    throw InvalidArgument("evaluate_disparity: disparity is " + std::to_string(disparity.cols) +
                          "x" + std::to_string(disparity.rows) + " but ground truth is " +
                          std::to_string(gt_px.cols) + "x" + std::to_string(gt_px.rows));
  }
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != gt_px.size())) {
    throw InvalidArgument("evaluate_disparity: mask must be CV_8UC1 of the ground truth's size");
  }
  DisparityErrors e;
  for (int y = 0; y < gt_px.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = gt_px.ptr<float>(y);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < gt_px.cols; ++x) {
      if (m != nullptr && m[x] != 255) continue;
      if (!std::isfinite(g[x])) continue;
      ++e.evaluated;
      if (!(std::isfinite(d[x]) && d[x] >= 0.0f)) continue;
      ++e.valid;
      if (std::abs(d[x] - g[x]) > bad_threshold_px) ++e.bad;
    }
  }
  return e;
}

namespace {
cv::Mat read(const std::string& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw IoError(path + ": no such file");
  }
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw IoError(path + ": cannot be read as an image");
  return m;
}
}  // namespace

cv::Mat load_grey(const std::string& path) { return read(path, cv::IMREAD_GRAYSCALE); }

cv::Mat load_mask(const std::string& path) { return read(path, cv::IMREAD_GRAYSCALE); }

cv::Mat load_ground_truth(const std::string& path, double scale) {
  if (!(std::isfinite(scale) && scale > 0.0)) {
    throw InvalidArgument("ground truth scale must be positive, got " + std::to_string(scale));
  }
  cv::Mat raw = read(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  cv::Mat gt;
  raw.convertTo(gt, CV_32F, 1.0 / scale);
  gt.setTo(std::numeric_limits<float>::quiet_NaN(), raw == 0);
  return gt;
}

MiddleburyPair load_middlebury(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  MiddleburyPair p;
  p.name = d.filename().string();
  if (p.name.empty()) p.name = d.parent_path().filename().string();
  const std::string info = (d / "info.txt").string();
  std::ifstream in(info);
  if (!in) throw IoError(info + ": cannot be opened");
  if (!(in >> p.gt_scale >> p.max_disparity) || p.gt_scale <= 0 || p.max_disparity <= 0) {
    throw ParseError(info + ": expected the ground-truth scale and the largest disparity");
  }
  p.left = load_grey((d / "imL.png").string());
  p.right = load_grey((d / "imR.png").string());
  p.gt_px = load_ground_truth((d / "groundtruth.png").string(), p.gt_scale);
  p.nonocc = load_mask((d / "nonocc.png").string());
  p.all = load_mask((d / "all.png").string());
  p.disc = load_mask((d / "disc.png").string());
  for (const cv::Mat* m : {&p.right, &p.gt_px, &p.nonocc, &p.all, &p.disc}) {
    if (m->size() != p.left.size()) {
      throw ParseError(dir + ": images of the pair differ in size");
    }
  }
  return p;
}

cv::Mat encode_disparity_u16(const cv::Mat& disparity, double scale) {
  if (disparity.type() != CV_32FC1) {
    throw InvalidArgument("encode_disparity_u16: disparity must be CV_32FC1");
  }
  cv::Mat out(disparity.size(), CV_16U);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    std::uint16_t* o = out.ptr<std::uint16_t>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      const double v = std::isfinite(d[x]) && d[x] > 0.0f ? std::round(d[x] * scale) : 0.0;
      o[x] = static_cast<std::uint16_t>(std::min(v, 65535.0));
    }
  }
  return out;
}

cv::Mat colorize_disparity(const cv::Mat& disparity, double max_disparity_px) {
  if (disparity.type() != CV_32FC1) {
    throw InvalidArgument("colorize_disparity: disparity must be CV_32FC1");
  }
  const double s = max_disparity_px > 0.0 ? 255.0 / max_disparity_px : 1.0;
  cv::Mat grey(disparity.size(), CV_8U), valid(disparity.size(), CV_8U);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    std::uint8_t* g = grey.ptr<std::uint8_t>(y);
    std::uint8_t* v = valid.ptr<std::uint8_t>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      const bool ok = std::isfinite(d[x]) && d[x] >= 0.0f;
      v[x] = ok ? 255 : 0;
      g[x] = ok ? cv::saturate_cast<std::uint8_t>(d[x] * s) : 0;
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar::all(0), valid == 0);
  return colour;
}

}  // namespace harmex::sense
