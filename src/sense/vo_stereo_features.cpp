#include "vo_stereo_features.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sense::detail {

namespace {

// Half size of the SAD window that refines the right image position (ORB-SLAM2's 11x11).
constexpr int kSadHalf = 5;

// Sub-pixel right position of a left feature: mean-removed SAD of a (2 kSadHalf + 1)^2
// window along the same rectified row, around the descriptor match, with a parabola
// through the minimum and its neighbours. NaN if the window leaves an image or the minimum
// sits at the edge of the search (no true minimum found).
double refine_right_u(const cv::Mat& left, const cv::Mat& right, double u_left, double v,
                      double u_right, int search_px) {
  const int ul = static_cast<int>(std::lround(u_left));
  const int row = static_cast<int>(std::lround(v));
  const int ur0 = static_cast<int>(std::lround(u_right));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (row - kSadHalf < 0 || row + kSadHalf >= left.rows || ul - kSadHalf < 0 ||
      ul + kSadHalf >= left.cols || ur0 - search_px - kSadHalf - 1 < 0 ||
      ur0 + search_px + kSadHalf + 1 >= right.cols) {
    return nan;
  }
  constexpr int kSide = 2 * kSadHalf + 1;
  double left_mean = 0.0;
  for (int dy = -kSadHalf; dy <= kSadHalf; ++dy) {
    const uchar* l = left.ptr<uchar>(row + dy);
    for (int dx = -kSadHalf; dx <= kSadHalf; ++dx) left_mean += l[ul + dx];
  }
  left_mean /= kSide * kSide;
  std::vector<double> sad(static_cast<std::size_t>(2 * search_px + 3));
  for (int s = -search_px - 1; s <= search_px + 1; ++s) {
    const int ur = ur0 + s;
    double right_mean = 0.0;
    for (int dy = -kSadHalf; dy <= kSadHalf; ++dy) {
      const uchar* r = right.ptr<uchar>(row + dy);
      for (int dx = -kSadHalf; dx <= kSadHalf; ++dx) right_mean += r[ur + dx];
    }
    right_mean /= kSide * kSide;
    double sum = 0.0;
    for (int dy = -kSadHalf; dy <= kSadHalf; ++dy) {
      const uchar* l = left.ptr<uchar>(row + dy);
      const uchar* r = right.ptr<uchar>(row + dy);
      for (int dx = -kSadHalf; dx <= kSadHalf; ++dx) {
        sum += std::abs((l[ul + dx] - left_mean) - (r[ur + dx] - right_mean));
      }
    }
    sad[static_cast<std::size_t>(s + search_px + 1)] = sum;
  }
  std::size_t best = 1;
  for (std::size_t i = 1; i + 1 < sad.size(); ++i) {
    if (sad[i] < sad[best]) best = i;
  }
  if (best == 1 || best + 2 == sad.size()) return nan;  // at the edge of the search
  const double a = sad[best - 1], b = sad[best], c = sad[best + 1];
  const double denom = a - 2.0 * b + c;
  const double delta = denom > 0.0 ? 0.5 * (a - c) / denom : 0.0;
  if (std::abs(delta) > 1.0) return nan;
  const double ur_centre = ur0 + (static_cast<int>(best) - search_px - 1) + delta;
  // The window was centred on the rounded left position; keep the disparity, not the
  // rounding.
  return u_left - (ul - ur_centre);
}

// The pyramid scale of a feature's level.
double level_scale(const VoParams& p, const cv::KeyPoint& k) {
  return std::pow(p.orb_scale_factor, k.octave);
}

// The ORB features of one image; row i of the descriptors describes keypoints[i].
struct Detections {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Detections detect(cv::ORB& orb, const cv::Mat& image, const VoParams& p) {
  Detections out;
  orb.detectAndCompute(image, cv::noArray(), out.keypoints, out.descriptors);
  // ORB reports a level-L corner at x_L s^L; the pyramid (cv::resize, pixel centres
  // aligned) puts that pixel's centre at (x_L + 1/2) s^L - 1/2. Without the correction every
  // coarse-level feature sits up to a third of a pixel up and left of its corner, and
  // which level finds a corner changes with distance: a bias that looks like motion.
  for (cv::KeyPoint& k : out.keypoints) {
    const float half = 0.5f * (static_cast<float>(level_scale(p, k)) - 1.0f);
    k.pt.x += half;
    k.pt.y += half;
  }
  return out;
}

// Right features by row: each listed on every row its tolerance band covers.
std::vector<std::vector<int>> index_rows(const std::vector<cv::KeyPoint>& kr, int rows,
                                         const VoParams& p) {
  std::vector<std::vector<int>> index(static_cast<std::size_t>(rows));
  for (int j = 0; j < static_cast<int>(kr.size()); ++j) {
    const double r = p.max_row_error_px * level_scale(p, kr[static_cast<std::size_t>(j)]);
    const double v = kr[static_cast<std::size_t>(j)].pt.y;
    const int lo = std::max(0, static_cast<int>(std::floor(v - r)));
    const int hi = std::min(rows - 1, static_cast<int>(std::ceil(v + r)));
    for (int y = lo; y <= hi; ++y) index[static_cast<std::size_t>(y)].push_back(j);
  }
  return index;
}

// Whether right feature b may match left feature a: a neighbouring pyramid level, within
// the row tolerance and the disparity range.
bool admissible(const cv::KeyPoint& a, const cv::KeyPoint& b, const VoParams& p) {
  if (std::abs(a.octave - b.octave) > 1) return false;
  const double sa = level_scale(p, a);
  const double tol = p.max_row_error_px * std::max(sa, level_scale(p, b));
  if (std::abs(a.pt.y - b.pt.y) > tol) return false;
  const double d = a.pt.x - b.pt.x;
  // A little slack: the sub-pixel refinement below sets the final disparity.
  return d >= p.min_disparity_px - 2.0 * sa && d <= p.max_disparity_px + 2.0 * sa;
}

// Best and second-best (a different corner) Hamming distance among candidates.
struct BestTwo {
  int best = -1;
  int best_distance = INT_MAX;
  int second_distance = INT_MAX;
};

// Left feature i against the right features listed on its row.
BestTwo best_two(const Detections& l, std::size_t i, const Detections& r,
                 const std::vector<int>& candidates, const VoParams& p) {
  const cv::KeyPoint& a = l.keypoints[i];
  const uchar* da = l.descriptors.ptr<uchar>(static_cast<int>(i));
  auto distance = [&](int j) {
    return cv::hal::normHamming(da, r.descriptors.ptr<uchar>(j), kDescriptorBytes);
  };
  BestTwo m;
  for (int j : candidates) {
    if (!admissible(a, r.keypoints[static_cast<std::size_t>(j)], p)) continue;
    const int dist = distance(j);
    if (dist < m.best_distance) {
      m.best_distance = dist;
      m.best = j;
    }
  }
  if (m.best < 0) return m;
  const cv::KeyPoint& best = r.keypoints[static_cast<std::size_t>(m.best)];
  for (int j : candidates) {
    const cv::KeyPoint& b = r.keypoints[static_cast<std::size_t>(j)];
    if (j == m.best || !admissible(a, b, p) || std::abs(b.pt.x - best.pt.x) <= kSameCornerPx) {
      continue;
    }
    m.second_distance = std::min(m.second_distance, distance(j));
  }
  return m;
}

// Left-right matches: best along the row band, ratio test against another corner.
std::vector<BestTwo> match_along_rows(const Detections& l, const Detections& r, int rows,
                                      const VoParams& p) {
  const std::vector<std::vector<int>> index = index_rows(r.keypoints, rows, p);
  std::vector<BestTwo> match(l.keypoints.size());
  for (std::size_t i = 0; i < l.keypoints.size(); ++i) {
    const int y = std::clamp(static_cast<int>(std::lround(l.keypoints[i].pt.y)), 0, rows - 1);
    match[i] = best_two(l, i, r, index[static_cast<std::size_t>(y)], p);
  }
  return match;
}

// One left feature per right feature: the closest descriptor wins. owner[j] is the left
// feature that keeps right feature j, -1 for none.
std::vector<int> owners(const std::vector<BestTwo>& match, std::size_t n_right, const VoParams& p) {
  std::vector<int> owner(n_right, -1);
  for (std::size_t i = 0; i < match.size(); ++i) {
    const BestTwo& m = match[i];
    if (m.best < 0 || m.best_distance > p.max_stereo_hamming) continue;
    if (m.second_distance != INT_MAX && m.best_distance >= p.stereo_ratio * m.second_distance) {
      continue;
    }
    int& o = owner[static_cast<std::size_t>(m.best)];
    if (o < 0 || match[static_cast<std::size_t>(o)].best_distance > m.best_distance) {
      o = static_cast<int>(i);
    }
  }
  return owner;
}

// The matched pair (a, b) refined to sub-pixel and triangulated; none if the refinement
// finds no minimum or the disparity leaves the range.
std::optional<StereoFeature> triangulate(const cv::Mat& left, const cv::Mat& right,
                                         const cv::KeyPoint& a, const cv::KeyPoint& b,
                                         const StereoRig& rig, const VoParams& p) {
  const double s = level_scale(p, a);
  const int search = std::max(2, static_cast<int>(std::ceil(2.0 * s)));
  const double ur = refine_right_u(left, right, a.pt.x, a.pt.y, b.pt.x, search);
  if (!std::isfinite(ur)) return std::nullopt;
  const double d = a.pt.x - ur;
  if (d < p.min_disparity_px || d > p.max_disparity_px) return std::nullopt;
  StereoFeature f;
  f.left = a.pt;
  f.u_right = ur;
  f.sigma_px = s;
  const double z = rig.fx * rig.baseline_m / d;
  f.p_camera = Eigen::Vector3d((a.pt.x - rig.cx) * z / rig.fx, (a.pt.y - rig.cy) * z / rig.fy, z);
  return f;
}

}  // namespace

cv::Mat to_grey(const cv::Mat& image, const char* which) {
  if (image.empty()) throw InvalidArgument(std::string("vo: ") + which + " image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw InvalidArgument(std::string("vo: ") + which +
                          " image must be 8-bit grey or BGR, got type " +
                          std::to_string(image.type()));
  }
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

StereoFeatureExtractor::StereoFeatureExtractor(const StereoRig& rig, const VoParams& params)
    : rig_(rig),
      params_(params),
      orb_(cv::ORB::create(params.max_features, static_cast<float>(params.orb_scale_factor),
                           params.orb_levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                           params.fast_threshold)) {}

FrameFeatures StereoFeatureExtractor::extract(const cv::Mat& left, const cv::Mat& right) const {
  const Detections l = detect(*orb_, left, params_);
  const Detections r = detect(*orb_, right, params_);
  FrameFeatures out;
  out.keypoints = static_cast<int>(l.keypoints.size());
  out.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  if (l.keypoints.empty() || r.keypoints.empty()) return out;

  const std::vector<BestTwo> match = match_along_rows(l, r, right.rows, params_);
  const std::vector<int> owner = owners(match, r.keypoints.size(), params_);
  for (std::size_t i = 0; i < l.keypoints.size(); ++i) {
    const BestTwo& m = match[i];
    if (m.best < 0 || owner[static_cast<std::size_t>(m.best)] != static_cast<int>(i)) continue;
    const std::optional<StereoFeature> f = triangulate(
        left, right, l.keypoints[i], r.keypoints[static_cast<std::size_t>(m.best)], rig_, params_);
    if (!f) continue;
    out.features.push_back(*f);
    out.descriptors.push_back(l.descriptors.row(static_cast<int>(i)));
  }
  return out;
}

}  // namespace harmex::sense::detail
