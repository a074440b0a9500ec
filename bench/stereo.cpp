// Stereo matching speed at the paper's image size (512x384, section VII.B) with 64
// disparities, one core: SAD5 against OpenCV's StereoBM in the same process (and SAD1,
// StereoSGBM, and SAD5's portable build for reference). cv::setNumThreads(1) keeps
// OpenCV's matchers on one thread, as SAD5 is. Prints frames per second and the ratio of
// SAD5's time to StereoBM's (goals: >= 20 fps, ratio <= 2).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "harmex/sense/disparity_eval.hpp"
#include "harmex/sense/matcher_factory.hpp"
#include "sense/sad5_isa.hpp"

namespace {

using harmex::sense::MatcherKind;

constexpr int kWidth = 512;
constexpr int kHeight = 384;
constexpr int kDisparities = 64;

// Middlebury Teddy scaled to 512x384 (real texture, occlusions, textureless parts); a
// seeded random texture if the shared data is missing.
struct Pair {
  cv::Mat left, right;
  Pair() {
    const std::string dir = std::string(HARMEX_SHARED_DATA_DIR) + "/middlebury/teddy";
    std::error_code ec;
    if (std::filesystem::is_directory(dir, ec)) {
      const auto p = harmex::sense::load_middlebury(dir);
      cv::resize(p.left, left, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_AREA);
      cv::resize(p.right, right, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_AREA);
    } else {
      cv::RNG rng(1);
      left.create(kHeight, kWidth, CV_8U);
      rng.fill(left, cv::RNG::UNIFORM, 0, 256);
      cv::GaussianBlur(left, left, cv::Size(0, 0), 1.0);
      right = cv::Mat(left.size(), CV_8U);
      left(cv::Rect(20, 0, kWidth - 20, kHeight))
          .copyTo(right(cv::Rect(0, 0, kWidth - 20, kHeight)));
      left(cv::Rect(kWidth - 20, 0, 20, kHeight))
          .copyTo(right(cv::Rect(kWidth - 20, 0, 20, kHeight)));
    }
  }
};

const Pair& pair() {
  static const Pair p;
  return p;
}

void run(benchmark::State& state, MatcherKind kind, bool portable) {
  cv::setNumThreads(1);
  harmex::sense::StereoMatcherParams params;
  params.kind = kind;
  params.num_disparities = kDisparities;
  auto matcher = harmex::sense::make_stereo_matcher(params);
  harmex::sense::sad5_detail::set_isa(portable ? harmex::sense::sad5_detail::Isa::kPortable
                                               : harmex::sense::sad5_detail::Isa::kAuto);
  cv::Mat d = matcher->compute(pair().left, pair().right);  // warm-up: buffers, pages
  for (auto _ : state) {
    d = matcher->compute(pair().left, pair().right);
    benchmark::DoNotOptimize(d.data);
  }
  harmex::sense::sad5_detail::set_isa(harmex::sense::sad5_detail::Isa::kAuto);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(run, sad5, MatcherKind::kSad5, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(run, bm, MatcherKind::kBm, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(run, sad1, MatcherKind::kSad1, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(run, sgbm, MatcherKind::kSgbm, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(run, sad5_portable, MatcherKind::kSad5, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Keeps each benchmark's time per frame (real and CPU, ms) for the ratio line: the best
// repetition, as other work on a shared machine only ever adds time
// (--benchmark_repetitions=N).
class Recorder : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::pair<double, double>> ms;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
      const double n = static_cast<double>(r.iterations);
      const std::pair<double, double> t{1e3 * r.real_accumulated_time / n,
                                        1e3 * r.cpu_accumulated_time / n};
      auto [it, fresh] = ms.emplace(r.run_name.function_name, t);
      if (!fresh) {
        it->second.first = std::min(it->second.first, t.first);
        it->second.second = std::min(it->second.second, t.second);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  cv::setNumThreads(1);
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  benchmark::Shutdown();
  const auto sad5 = rec.ms.find("run/sad5");
  const auto bm = rec.ms.find("run/bm");
  if (sad5 != rec.ms.end() && bm != rec.ms.end()) {
    std::printf(
        "stereo %dx%d, %d disparities, one thread%s, best repetition:\n"
        "  SAD5 %.2f ms real, %.2f ms CPU (%.1f fps by CPU time)\n"
        "  StereoBM %.2f ms real, %.2f ms CPU (%.1f fps by CPU time)\n"
        "  SAD5 / StereoBM time ratio %.2f (real), %.2f (CPU)\n",
        kWidth, kHeight, kDisparities,
        harmex::sense::sad5_detail::avx2_available() ? ", SAD5 AVX2 build" : "", sad5->second.first,
        sad5->second.second, 1e3 / sad5->second.second, bm->second.first, bm->second.second,
        1e3 / bm->second.second, sad5->second.first / bm->second.first,
        sad5->second.second / bm->second.second);
  }
  return 0;
}
