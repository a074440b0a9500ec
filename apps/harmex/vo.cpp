// `harmex vo`: stereo visual odometry (section V-2) over a folder of stereo pairs. Writes
// the trajectory in TUM format (`timestamp tx ty tz qx qy qz qw`, one line per frame, the
// left rectified camera's optical frame; a frame that could not be tracked repeats the
// last pose) and, given a ground-truth TUM file, prints the absolute trajectory error
// (RMSE after a rigid alignment) and the relative pose error per metre.
//
// Layouts of --sequence DIR:
//   EuRoC: DIR/cam0/data/*.png (left), DIR/cam1/data/*.png (right), raw images with
//          DIR/cam0/sensor.yaml and DIR/cam1/sensor.yaml; rectified before tracking.
//   plain: DIR/left/*, DIR/right/* (same file names), already rectified, with a
//          calibration YAML (--calib FILE, or DIR/calib.yaml):
//            fx: 435.2          # focal lengths, pixels
//            fy: 435.2
//            cx: 367.4          # principal point, pixels
//            cy: 252.2
//            baseline_m: 0.110  # right camera along the left's +x, metres
//          --calib FILE with the EuRoC layout also means: already rectified, use this rig.
// Timestamps: a file name that is an integer is nanoseconds (EuRoC); otherwise frame i is
// at i / --rate-hz seconds. Exit 0 when at least one frame was tracked, 1 when none was
// (the result is still printed and written), 2 for bad input (one-line harmex::Error).
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/sense/disparity_eval.hpp"
#include "harmex/sense/stereo_rectifier.hpp"
#include "harmex/sense/trajectory.hpp"
#include "harmex/sense/visual_odometry.hpp"

namespace harmex::cli {

namespace {

namespace fs = std::filesystem;

struct VoOptions {
  std::string sequence;
  std::string calib;
  std::string gt;
  std::string out;
  double rate_hz = 20.0;
  double rpe_segment_m = 1.0;
  bool json = false;
  bool per_frame = false;
};

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

bool folder_exists(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The rectified rig of the plain layout's calibration file.
sense::StereoRig load_rig_yaml(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError(path + ": no such calibration file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParseError(path + ": not valid YAML (" + e.msg + ")");
  }
  auto number = [&](const char* key) {
    const YAML::Node n = root[key];
    if (!n || !n.IsScalar()) {
      throw ParseError(path + ": field '" + key +
                       "' is missing (expected fx, fy, cx, cy, baseline_m of the rectified pair)");
    }
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw ParseError(path + ": field '" + key + "' must be a number");
    }
  };
  if (!root.IsMap()) throw ParseError(path + ": expected a map with fx, fy, cx, cy, baseline_m");
  sense::StereoRig rig{number("fx"), number("fy"), number("cx"), number("cy"),
                       number("baseline_m")};
  try {
    rig.validate();
  } catch (const InvalidArgument& e) {
    throw ParseError(path + ": " + e.what());
  }
  return rig;
}

bool is_integer(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm" ||
         ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

struct Frame {
  fs::path left, right;
  double timestamp_s = 0.0;
};

std::vector<Frame> list_frames(const fs::path& left_dir, const fs::path& right_dir,
                               double rate_hz) {
  std::vector<fs::path> names;
  for (const auto& e : fs::directory_iterator(left_dir)) {
    if (e.is_regular_file() && is_image(e.path())) names.push_back(e.path().filename());
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) throw IoError(left_dir.string() + ": no images");
  const bool stamped = std::all_of(names.begin(), names.end(),
                                   [](const fs::path& n) { return is_integer(n.stem().string()); });
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < names.size(); ++i) {
    Frame f;
    f.left = left_dir / names[i];
    f.right = right_dir / names[i];
    std::error_code ec;
    if (!fs::is_regular_file(f.right, ec)) {
      throw IoError(f.right.string() +
                    ": missing (every left image needs a right one of the "
                    "same name)");
    }
    // EuRoC names are nanoseconds since the epoch.
    f.timestamp_s =
        stamped ? std::stod(names[i].stem().string()) * 1e-9 : static_cast<double>(i) / rate_hz;
    frames.push_back(f);
  }
  if (stamped) {
    // Integer-named files in name order are in time order only if the names have the same
    // length; sort by time to be sure, and reject repeats.
    std::sort(frames.begin(), frames.end(),
              [](const Frame& a, const Frame& b) { return a.timestamp_s < b.timestamp_s; });
    for (std::size_t i = 1; i < frames.size(); ++i) {
      if (!(frames[i].timestamp_s > frames[i - 1].timestamp_s)) {
        throw ParseError(frames[i].left.string() + ": timestamp repeats the previous frame's");
      }
    }
  }
  return frames;
}

int run_vo(const VoOptions& o) {
  if (!(o.rate_hz > 0.0) || !std::isfinite(o.rate_hz)) {
    throw InvalidArgument("vo: --rate-hz must be positive");
  }
  if (!(o.rpe_segment_m > 0.0) || !std::isfinite(o.rpe_segment_m)) {
    throw InvalidArgument("vo: --rpe-segment-m must be positive");
  }
  const fs::path dir(o.sequence);
  if (!folder_exists(dir)) throw IoError(o.sequence + ": no such folder");
  std::string layout;
  fs::path left_dir, right_dir;
  if (folder_exists(dir / "cam0" / "data") && folder_exists(dir / "cam1" / "data")) {
    layout = "euroc";
    left_dir = dir / "cam0" / "data";
    right_dir = dir / "cam1" / "data";
  } else if (folder_exists(dir / "left") && folder_exists(dir / "right")) {
    layout = "plain";
    left_dir = dir / "left";
    right_dir = dir / "right";
  } else {
    throw IoError(o.sequence +
                  ": expected cam0/data and cam1/data (EuRoC) or left/ and right/ folders");
  }

  std::optional<sense::StereoRectifier> rectifier;
  sense::StereoRig rig;
  if (!o.calib.empty()) {
    rig = load_rig_yaml(o.calib);
  } else if (layout == "euroc") {
    rectifier.emplace(sense::load_euroc_stereo_dir(dir.string()));
    rig = rectifier->rig();
  } else if (fs::exists(dir / "calib.yaml")) {
    rig = load_rig_yaml((dir / "calib.yaml").string());
  } else {
    throw IoError(o.sequence +
                  ": the plain layout needs --calib FILE or calib.yaml (fx, fy, cx, cy, "
                  "baseline_m of the rectified pair)");
  }
  const std::vector<Frame> frames = list_frames(left_dir, right_dir, o.rate_hz);
  std::optional<sense::Trajectory> reference;
  if (!o.gt.empty()) reference = sense::read_tum(o.gt);

  sense::StereoVisualOdometry vo(rig);
  sense::Trajectory trajectory;
  std::map<std::string, int> statuses;
  int tracked = 0, keyframes = 0;
  std::string last_failure;
  nlohmann::json per_frame = nlohmann::json::array();
  std::ostringstream frame_lines;
  const auto t0 = std::chrono::steady_clock::now();
  cv::Size size;
  for (const Frame& f : frames) {
    cv::Mat left = sense::load_grey(f.left.string());
    cv::Mat right = sense::load_grey(f.right.string());
    if (rectifier) {
      cv::Mat l, r;
      rectifier->rectify(left, right, l, r);
      left = l;
      right = r;
    }
    if (left.size() != right.size()) {
      throw InvalidArgument(f.right.string() + ": size differs from " + f.left.string());
    }
    size = left.size();
    const sense::VoFrameResult r = vo.track(left, right, f.timestamp_s);
    ++statuses[sense::to_string(r.status)];
    if (sense::is_tracked(r.status)) {
      ++tracked;
    } else {
      last_failure = f.left.filename().string() + ": " + r.message;
    }
    keyframes += r.keyframe ? 1 : 0;
    trajectory.push_back({f.timestamp_s, r.T_world_camera});
    if (o.per_frame) {
      per_frame.push_back({{"file", f.left.filename().string()},
                           {"timestamp_s", f.timestamp_s},
                           {"status", sense::to_string(r.status)},
                           {"features", r.features},
                           {"matches", r.matches},
                           {"inliers", r.inliers},
                           {"keyframe", r.keyframe},
                           {"message", r.message}});
      frame_lines << f.left.filename().string() << ": " << sense::to_string(r.status) << ", "
                  << r.features << " features, " << r.matches << " matches, " << r.inliers
                  << " inliers" << (r.keyframe ? ", keyframe" : "") << "\n";
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // How far the estimate moved: along the path, and the largest turn from the first frame.
  double turned_deg = 0.0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    turned_deg += Eigen::AngleAxisd(trajectory[i - 1].T_world_camera.linear().transpose() *
                                    trajectory[i].T_world_camera.linear())
                      .angle() *
                  180.0 / std::numbers::pi;
  }
  const double path_m = sense::path_length_m(trajectory);

  nlohmann::json j;
  j["sequence"] = o.sequence;
  j["layout"] = layout;
  j["rectified_here"] = rectifier.has_value();
  j["width"] = size.width;
  j["height"] = size.height;
  j["rig"] = {{"fx", rig.fx},
              {"fy", rig.fy},
              {"cx", rig.cx},
              {"cy", rig.cy},
              {"baseline_m", rig.baseline_m}};
  j["frames"] = frames.size();
  j["tracked"] = tracked;
  j["keyframes"] = keyframes;
  j["statuses"] = statuses;
  j["path_length_m"] = path_m;
  j["turned_deg"] = turned_deg;
  j["ms_per_frame"] = 1000.0 * seconds / static_cast<double>(frames.size());
  if (o.per_frame) j["per_frame"] = per_frame;
  std::ostringstream text;
  text << frame_lines.str();
  text << "vo: " << frames.size() << " frames (" << layout << ", " << size.width << "x"
       << size.height << (rectifier ? " rectified" : "") << ", fx " << fixed(rig.fx, 2)
       << ", baseline " << fixed(rig.baseline_m, 4) << " m), " << tracked << " tracked, "
       << keyframes << " keyframes, " << fixed(1000.0 * seconds / frames.size(), 1)
       << " ms per frame\n";
  text << "estimate: path " << fixed(path_m, 4) << " m, turned " << fixed(turned_deg, 3)
       << " deg\n";
  if (tracked < static_cast<int>(frames.size())) {
    text << "not tracked:";
    for (const auto& [name, count] : statuses) {
      if (name != sense::to_string(sense::VoStatus::kOk) &&
          name != sense::to_string(sense::VoStatus::kInitialized)) {
        text << " " << name << " " << count;
      }
    }
    text << " (last: " << last_failure << ")\n";
  }

  if (reference) {
    const sense::AteResult ate = sense::absolute_trajectory_error(trajectory, *reference);
    sense::RpeParams rp;
    rp.segment_length_m = o.rpe_segment_m;
    const sense::RpeResult rpe = sense::relative_pose_error(trajectory, *reference, rp);
    j["ate"] = {{"status", sense::to_string(ate.status)},
                {"pairs", ate.pairs},
                {"rmse_m", ate.rmse_m},
                {"mean_m", ate.mean_m},
                {"median_m", ate.median_m},
                {"max_m", ate.max_m}};
    j["rpe"] = {{"status", sense::to_string(rpe.status)},
                {"segment_length_m", rp.segment_length_m},
                {"segments", rpe.segments},
                {"translation_rmse_per_m", rpe.translation_rmse_per_m},
                {"rotation_rmse_deg_per_m", rpe.rotation_rmse_deg_per_m}};
    j["reference_path_length_m"] = sense::path_length_m(*reference);
    if (ate.status == sense::TrajectoryErrorStatus::kOk) {
      text << "ate: rmse " << fixed(ate.rmse_m, 4) << " m (max " << fixed(ate.max_m, 4)
           << " m) over " << ate.pairs << " poses, after a rigid alignment\n";
    } else {
      text << "ate: n/a (" << ate.message << ")\n";
    }
    if (rpe.status == sense::TrajectoryErrorStatus::kOk) {
      text << "rpe: " << fixed(100.0 * rpe.translation_rmse_per_m, 3) << "% of distance, "
           << fixed(rpe.rotation_rmse_deg_per_m, 4) << " deg/m (rmse over " << rpe.segments
           << " segments of " << fixed(rp.segment_length_m, 2) << " m)\n";
    } else {
      text << "rpe: n/a (" << rpe.message << ")\n";
    }
  }
  if (!o.out.empty()) {
    const fs::path out(o.out);
    std::error_code ec;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    sense::write_tum(o.out, trajectory);
    j["out"] = o.out;
    text << "wrote " << o.out << " (TUM: timestamp tx ty tz qx qy qz qw)\n";
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << text.str();
  }
  return tracked > 0 ? 0 : 1;
}

}  // namespace

void add_vo_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<VoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "vo", "Stereo visual odometry over a folder of stereo pairs (EuRoC or left/ right/)");
  cmd->add_option("--sequence", o->sequence,
                  "folder: cam0/data + cam1/data with sensor.yaml (EuRoC, raw) or left/ + "
                  "right/ (rectified)")
      ->required();
  cmd->add_option("--calib", o->calib,
                  "rectified rig YAML (fx, fy, cx, cy, baseline_m); the images are then taken "
                  "as rectified");
  cmd->add_option("--gt", o->gt, "ground-truth trajectory (TUM) for the ATE and RPE");
  cmd->add_option("--out", o->out, "trajectory to write (TUM)");
  cmd->add_option("--rate-hz", o->rate_hz,
                  "frame rate for file names that are not nanosecond timestamps")
      ->capture_default_str();
  cmd->add_option("--rpe-segment-m", o->rpe_segment_m, "RPE segment length along the reference")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_flag("--per-frame", o->per_frame,
                "also print each frame's status, features, matches and inliers");
  cmd->callback([o, &exit_code]() { exit_code = run_vo(*o); });
}

}  // namespace harmex::cli
