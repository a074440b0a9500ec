#include "harmex/sense/stereo_matcher.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/sense/matcher_factory.hpp"

namespace harmex::sense {

namespace {
std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

cv::Mat to_grey(const cv::Mat& img, const char* who, const char* side) {
  if (img.empty()) throw InvalidArgument(std::string(who) + ": " + side + " image is empty");
  switch (img.type()) {
    case CV_8UC1:
      return img;
    case CV_8UC3: {
      cv::Mat g;
      cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
      return g;
    }
    case CV_8UC4: {
      cv::Mat g;
      cv::cvtColor(img, g, cv::COLOR_BGRA2GRAY);
      return g;
    }
    default:
      throw InvalidArgument(std::string(who) + ": " + side +
                            " image must be 8-bit grey (CV_8UC1) or colour, got type " +
                            std::to_string(img.type()));
  }
}
}  // namespace

const char* to_string(MatcherKind kind) {
  switch (kind) {
    case MatcherKind::kSad5:
      return "sad5";
    case MatcherKind::kSad1:
      return "sad1";
    case MatcherKind::kBm:
      return "bm";
    case MatcherKind::kSgbm:
      return "sgbm";
  }
  return "?";
}

MatcherKind parse_matcher_kind(std::string_view name) {
  if (name == "sad5") return MatcherKind::kSad5;
  if (name == "sad1") return MatcherKind::kSad1;
  if (name == "bm") return MatcherKind::kBm;
  if (name == "sgbm") return MatcherKind::kSgbm;
  throw InvalidArgument("stereo: unknown matcher '" + std::string(name) +
                        "', expected sad5, sad1, bm or sgbm");
}

void prepare_stereo_pair(const cv::Mat& left, const cv::Mat& right, const char* who,
                         cv::Mat& left_grey, cv::Mat& right_grey) {
  left_grey = to_grey(left, who, "left");
  right_grey = to_grey(right, who, "right");
  if (left_grey.size() != right_grey.size()) {
    throw InvalidArgument(std::string(who) + ": left and right images differ in size (" +
                          size_text(left_grey) + " vs " + size_text(right_grey) + ")");
  }
}

cv::Mat from_opencv_disparity(const cv::Mat& disparity_x16, int min_disparity) {
  if (disparity_x16.type() != CV_16SC1) {
    throw InvalidArgument("stereo: expected OpenCV's CV_16SC1 fixed-point disparity");
  }
  cv::Mat out(disparity_x16.size(), CV_32F);
  const int invalid_below = min_disparity * 16;
  for (int y = 0; y < out.rows; ++y) {
    const std::int16_t* s = disparity_x16.ptr<std::int16_t>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) {
      o[x] = s[x] < invalid_below ? std::numeric_limits<float>::quiet_NaN()
                                  : static_cast<float>(s[x]) / 16.0f;
    }
  }
  return out;
}

void StereoMatcherParams::validate() const {
  if (num_disparities < 1 || num_disparities > 512) {
    throw InvalidArgument("stereo: num_disparities must be in [1, 512], got " +
                          std::to_string(num_disparities));
  }
}

std::unique_ptr<StereoMatcher> make_stereo_matcher(const StereoMatcherParams& params) {
  params.validate();
  switch (params.kind) {
    case MatcherKind::kSad5: {
      Sad5Params p = params.sad5;
      p.windows = SupportWindows::kFive;
      p.num_disparities = params.num_disparities;
      return std::make_unique<Sad5Matcher>(p);
    }
    case MatcherKind::kSad1: {
      Sad5Params five = params.sad5;
      five.windows = SupportWindows::kFive;
      Sad5Params p = Sad5Params::same_area_single(five);
      p.num_disparities = params.num_disparities;
      return std::make_unique<Sad5Matcher>(p);
    }
    case MatcherKind::kBm: {
      BmParams p = params.bm;
      p.num_disparities = params.num_disparities;
      return std::make_unique<BmMatcher>(p);
    }
    case MatcherKind::kSgbm: {
      SgbmParams p = params.sgbm;
      p.num_disparities = params.num_disparities;
      return std::make_unique<SgbmMatcher>(p);
    }
  }
  throw InvalidArgument("stereo: unknown matcher kind");
}

}  // namespace harmex::sense
