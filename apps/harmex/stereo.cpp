// `harmex stereo`: match one stereo pair, optionally rectify it first (--calib) and score it
// against ground truth (--gt, --mask). Writes the disparity as a 16-bit PNG (disparity x16,
// or x the ground truth's scale when --gt-scale is given; 0 = invalid) and a colour
// preview <out stem>_preview.png beside it.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/sense/disparity_eval.hpp"
#include "harmex/sense/matcher_factory.hpp"
#include "harmex/sense/stereo_rectifier.hpp"

namespace harmex::cli {

namespace {

namespace fs = std::filesystem;
using sense::StereoMatcherParams;

struct StereoOptions {
  std::string left, right;
  std::string matcher = "sad5";
  int max_disparity = 63;
  std::string gt;
  double gt_scale = 0.0;
  std::vector<std::string> masks;
  std::string out;
  bool json = false;
  bool no_filters = false;
  std::vector<std::string> calib;
  std::vector<std::string> params;
  int threads = -1;
};

int to_int(const std::string& key, const std::string& v) {
  try {
    std::size_t used = 0;
    const int i = std::stoi(v, &used);
    if (used == v.size()) return i;
  } catch (const std::exception&) {
  }
  throw InvalidArgument("stereo: -p " + key + " expects an integer, got '" + v + "'");
}

double to_double(const std::string& key, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) return d;
  } catch (const std::exception&) {
  }
  throw InvalidArgument("stereo: -p " + key + " expects a number, got '" + v + "'");
}

bool to_bool(const std::string& key, const std::string& v) {
  if (v == "1" || v == "true" || v == "on") return true;
  if (v == "0" || v == "false" || v == "off") return false;
  throw InvalidArgument("stereo: -p " + key + " expects true or false, got '" + v + "'");
}

// `-p key=value` overrides of the matcher parameters (the fields of Sad5Params, BmParams
// and SgbmParams, prefixed by sad5., bm., sgbm.).
void apply_param(StereoMatcherParams& mp, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) {
    throw InvalidArgument("stereo: -p expects key=value, got '" + kv + "'");
  }
  const std::string key = kv.substr(0, eq);
  const std::string v = kv.substr(eq + 1);
  using Setter = std::function<void(const std::string&)>;
  auto i = [&](int& field) -> Setter {
    return [&, key](const std::string& s) { field = to_int(key, s); };
  };
  const std::map<std::string, Setter> setters = {
      {"sad5.window_width_px", i(mp.sad5.window_width_px)},
      {"sad5.window_height_px", i(mp.sad5.window_height_px)},
      {"sad5.corner_shift_x_px", i(mp.sad5.corner_shift_x_px)},
      {"sad5.corner_shift_y_px", i(mp.sad5.corner_shift_y_px)},
      {"sad5.prefilter_cap", i(mp.sad5.prefilter_cap)},
      {"sad5.lr_tolerance_px", i(mp.sad5.lr_tolerance_px)},
      {"sad5.uniqueness_ratio_pct", i(mp.sad5.uniqueness_ratio_pct)},
      {"sad5.min_texture", [&](const std::string& s) { mp.sad5.min_texture = to_double(key, s); }},
      {"sad5.subpixel", [&](const std::string& s) { mp.sad5.subpixel = to_bool(key, s); }},
      {"sad5.prefilter",
       [&](const std::string& s) {
         if (s == "none") {
           mp.sad5.prefilter = sense::Prefilter::kNone;
         } else if (s == "xsobel") {
           mp.sad5.prefilter = sense::Prefilter::kXSobel;
         } else {
           throw InvalidArgument("stereo: -p sad5.prefilter expects none or xsobel, got '" + s +
                                 "'");
         }
       }},
      {"bm.block_size_px", i(mp.bm.block_size_px)},
      {"bm.prefilter_cap", i(mp.bm.prefilter_cap)},
      {"bm.texture_threshold", i(mp.bm.texture_threshold)},
      {"bm.uniqueness_ratio_pct", i(mp.bm.uniqueness_ratio_pct)},
      {"bm.speckle_window_px", i(mp.bm.speckle_window_px)},
      {"bm.speckle_range_px", i(mp.bm.speckle_range_px)},
      {"bm.disp12_max_diff_px", i(mp.bm.disp12_max_diff_px)},
      {"sgbm.block_size_px", i(mp.sgbm.block_size_px)},
      {"sgbm.p1", i(mp.sgbm.p1)},
      {"sgbm.p2", i(mp.sgbm.p2)},
      {"sgbm.prefilter_cap", i(mp.sgbm.prefilter_cap)},
      {"sgbm.uniqueness_ratio_pct", i(mp.sgbm.uniqueness_ratio_pct)},
      {"sgbm.speckle_window_px", i(mp.sgbm.speckle_window_px)},
      {"sgbm.speckle_range_px", i(mp.sgbm.speckle_range_px)},
      {"sgbm.disp12_max_diff_px", i(mp.sgbm.disp12_max_diff_px)},
      {"sgbm.mode",
       [&](const std::string& s) {
         static const std::map<std::string, int> modes = {{"sgbm", cv::StereoSGBM::MODE_SGBM},
                                                          {"hh", cv::StereoSGBM::MODE_HH},
                                                          {"3way", cv::StereoSGBM::MODE_SGBM_3WAY},
                                                          {"hh4", cv::StereoSGBM::MODE_HH4}};
         const auto it = modes.find(s);
         if (it == modes.end()) {
           throw InvalidArgument("stereo: -p sgbm.mode expects sgbm, hh, 3way or hh4, got '" + s +
                                 "'");
         }
         mp.sgbm.mode = it->second;
       }},
  };
  const auto it = setters.find(key);
  if (it == setters.end()) {
    std::string known;
    for (const auto& [k, _] : setters) known += (known.empty() ? "" : ", ") + k;
    throw InvalidArgument("stereo: unknown parameter '" + key + "' (known: " + known + ")");
  }
  it->second(v);
}

// Every matcher's rejection filters off: plain winner-take-all matching, every pixel valid
// (except where a matcher cannot match at all, as StereoBM's left border).
void disable_filters(StereoMatcherParams& mp) {
  mp.sad5.lr_tolerance_px = -1;
  mp.sad5.uniqueness_ratio_pct = 0;
  mp.sad5.min_texture = 0.0;
  mp.bm.texture_threshold = 0;
  mp.bm.uniqueness_ratio_pct = 0;
  mp.bm.speckle_window_px = 0;
  mp.bm.disp12_max_diff_px = -1;
  mp.sgbm.uniqueness_ratio_pct = 0;
  mp.sgbm.speckle_window_px = 0;
  mp.sgbm.disp12_max_diff_px = -1;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void run_stereo(const StereoOptions& o) {
  StereoMatcherParams mp;
  mp.kind = sense::parse_matcher_kind(o.matcher);
  if (o.max_disparity < 0 || o.max_disparity > 511) {
    throw InvalidArgument("stereo: --max-disp must be in [0, 511], got " +
                          std::to_string(o.max_disparity));
  }
  mp.num_disparities = o.max_disparity + 1;
  if (o.no_filters) disable_filters(mp);
  for (const auto& kv : o.params) apply_param(mp, kv);
  if (!o.gt.empty() && !(o.gt_scale > 0.0)) {
    throw InvalidArgument("stereo: --gt needs --gt-scale S > 0 (the ground truth stores d x S)");
  }
  if (!o.masks.empty() && o.gt.empty()) {
    throw InvalidArgument("stereo: --mask needs --gt");
  }

  cv::Mat left = sense::load_grey(o.left);
  cv::Mat right = sense::load_grey(o.right);
  std::optional<sense::StereoRig> rig;
  if (!o.calib.empty()) {
    sense::StereoCalibration calib;
    if (o.calib.size() == 2) {
      calib = sense::load_euroc_stereo(o.calib[0], o.calib[1]);
    } else if (fs::is_directory(o.calib[0])) {
      calib = sense::load_euroc_stereo_dir(o.calib[0]);
    } else {
      throw InvalidArgument(
          "stereo: --calib takes LEFT.yaml RIGHT.yaml, or a folder with "
          "cam0/sensor.yaml and cam1/sensor.yaml; got '" +
          o.calib[0] + "'");
    }
    const sense::StereoRectifier rectifier(calib);
    cv::Mat l, r;
    rectifier.rectify(left, right, l, r);
    left = l;
    right = r;
    rig = rectifier.rig();
  }

  if (o.threads >= 0) cv::setNumThreads(o.threads);
  auto matcher = sense::make_stereo_matcher(mp);
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat disparity = matcher->compute(left, right);
  const double time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  const sense::DisparityErrors all_pixels =
      sense::evaluate_disparity(disparity, cv::Mat::zeros(disparity.size(), CV_32F));
  nlohmann::json j;
  j["matcher"] = sense::to_string(mp.kind);
  j["width"] = disparity.cols;
  j["height"] = disparity.rows;
  j["max_disparity"] = matcher->num_disparities() - 1;
  j["time_ms"] = time_ms;
  j["valid_pct"] = all_pixels.density_pct();
  std::ostringstream text;
  text << "stereo: " << sense::to_string(mp.kind) << ", " << disparity.cols << "x" << disparity.rows
       << ", disparities 0.." << matcher->num_disparities() - 1 << ", " << fixed(time_ms, 1)
       << " ms, " << fixed(all_pixels.density_pct(), 1) << "% valid\n";

  if (rig) {
    const DepthImage depth = sense::disparity_to_depth(disparity, *rig);
    std::vector<float> z;
    for (float v : depth.depth_m) {
      if (DepthImage::is_valid(v)) z.push_back(v);
    }
    std::sort(z.begin(), z.end());
    const double median = z.empty() ? 0.0 : z[z.size() / 2];
    j["rig"] = {{"fx", rig->fx},
                {"fy", rig->fy},
                {"cx", rig->cx},
                {"cy", rig->cy},
                {"baseline_m", rig->baseline_m}};
    j["median_depth_m"] = median;
    text << "rectified: fx " << fixed(rig->fx, 2) << " cx " << fixed(rig->cx, 2) << " cy "
         << fixed(rig->cy, 2) << " baseline " << fixed(rig->baseline_m, 4) << " m; median depth "
         << fixed(median, 2) << " m\n";
  }

  if (!o.gt.empty()) {
    const cv::Mat gt = sense::load_ground_truth(o.gt, o.gt_scale);
    std::vector<std::string> masks = o.masks;
    if (masks.empty()) masks.push_back("");
    j["masks"] = nlohmann::json::array();
    for (const auto& m : masks) {
      const cv::Mat mask = m.empty() ? cv::Mat() : sense::load_mask(m);
      const sense::DisparityErrors e = sense::evaluate_disparity(disparity, gt, mask);
      const std::string name = m.empty() ? "known ground truth" : m;
      j["masks"].push_back({{"mask", m},
                            {"evaluated", e.evaluated},
                            {"valid", e.valid},
                            {"bad", e.bad},
                            {"bad_dense_pct", e.bad_dense_pct()},
                            {"bad_sparse_pct", e.bad_sparse_pct()},
                            {"density_pct", e.density_pct()}});
      text << "bad pixels (|d - d_gt| > 1) over " << name << ": dense "
           << fixed(e.bad_dense_pct(), 2) << "%, sparse " << fixed(e.bad_sparse_pct(), 2)
           << "% at density " << fixed(e.density_pct(), 1) << "%\n";
    }
  }

  if (!o.out.empty()) {
    const double scale = o.gt_scale > 0.0 ? o.gt_scale : 16.0;
    const fs::path out(o.out);
    fs::path preview = out;
    preview.replace_filename(out.stem().string() + "_preview.png");
    std::error_code ec;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    bool ok = false;
    try {
      ok = cv::imwrite(out.string(), sense::encode_disparity_u16(disparity, scale)) &&
           cv::imwrite(preview.string(),
                       sense::colorize_disparity(disparity, matcher->num_disparities() - 1));
    } catch (const cv::Exception& e) {
      throw IoError(o.out + ": cannot be written (" + e.err + ")");
    }
    if (!ok) throw IoError(o.out + ": cannot be written");
    j["out"] = out.string();
    j["preview"] = preview.string();
    j["out_scale"] = scale;
    text << "wrote " << out.string() << " (disparity x" << fixed(scale, 0) << ", 0 = invalid) and "
         << preview.string() << "\n";
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << text.str();
  }
}

}  // namespace

void add_stereo_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<StereoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "stereo", "Match a stereo pair (SAD5, SAD1, StereoBM, StereoSGBM) and score it");
  cmd->add_option("--left", o->left, "left (reference) image")->required();
  cmd->add_option("--right", o->right, "right image")->required();
  cmd->add_option("--matcher", o->matcher, "sad5, sad1, bm or sgbm")
      ->check(CLI::IsMember({"sad5", "sad1", "bm", "sgbm"}))
      ->capture_default_str();
  cmd->add_option("--max-disp", o->max_disparity,
                  "largest disparity searched (0..N; bm and sgbm round N+1 up to 16s)")
      ->capture_default_str();
  cmd->add_option("--gt", o->gt, "ground-truth disparity PNG (d x scale, 0 = unknown)");
  cmd->add_option("--gt-scale", o->gt_scale, "scale of the ground truth (Tsukuba 16, Venus 8)");
  cmd->add_option("--mask", o->masks, "evaluation masks (255 = evaluated), one or more");
  cmd->add_option("--out", o->out, "disparity PNG to write (16-bit, d x16 or x gt-scale)");
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_flag("--no-filters", o->no_filters,
                "turn off every matcher's rejection filters (left-right, uniqueness, texture, "
                "speckle)");
  cmd->add_option("--calib", o->calib,
                  "rectify first: LEFT_SENSOR.yaml RIGHT_SENSOR.yaml, or a EuRoC folder")
      ->expected(1, 2);
  cmd->add_option("--threads", o->threads,
                  "OpenCV threads for bm and sgbm (1: one core, as sad5; default: OpenCV's)");
  cmd->add_option("-p,--param", o->params,
                  "matcher parameter override key=value, e.g. sad5.uniqueness_ratio_pct=5");
  cmd->callback([o, &exit_code]() {
    run_stereo(*o);
    exit_code = 0;
  });
}

}  // namespace harmex::cli
