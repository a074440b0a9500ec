// The run-setting keys (config_table.hpp) and the text form of each value type.
#include "config_table.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <type_traits>
#include <utility>

namespace harmex::io::detail {

namespace {

// --- Plain values: the text dump_config writes and the loader reads back exactly. -------

std::string format_value(bool v) { return v ? "true" : "false"; }
std::string format_value(int v) { return std::to_string(v); }
std::string format_value(std::uint64_t v) { return std::to_string(v); }

/// The shortest text that reads back to the same double (std::to_chars' guarantee), so a
/// dumped config loads to an equal one.
std::string format_value(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool parse_value(const std::string& s, bool& out) {
  if (s == "true" || s == "false") {
    out = s == "true";
    return true;
  }
  return false;
}

/// Whole-string integer in [lo, hi], base 10 (no octal surprise from a leading 0).
template <class T>
bool parse_integer(const std::string& s, T& out) {
  T v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, 10);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  out = v;
  return true;
}

bool parse_value(const std::string& s, int& out) { return parse_integer(s, out); }
bool parse_value(const std::string& s, std::uint64_t& out) { return parse_integer(s, out); }

bool parse_value(const std::string& s, double& out) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

const char* expected_of(bool) { return "true or false"; }
const char* expected_of(int) { return "an integer"; }
const char* expected_of(std::uint64_t) { return "a non-negative integer"; }
const char* expected_of(double) { return "a finite number"; }

// --- Enums (and OpenCV's int modes) by name. --------------------------------------------

template <class T>
using Names = std::vector<std::pair<T, std::string>>;

/// Each value with the name its module's to_string gives it (found by ADL).
template <class E>
Names<E> spelled(std::initializer_list<E> values) {
  Names<E> n;
  for (E v : values) n.emplace_back(v, to_string(v));
  return n;
}

Names<field::SolverType> names_of(field::SolverType) {
  using enum field::SolverType;
  return spelled({kGaussSeidel, kSor, kMultigrid});
}

Names<field::StopRule> names_of(field::StopRule) {
  using enum field::StopRule;
  return spelled({kAuto, kRelativeResidual, kMaxRelativeChange});
}

// field has no to_string for Krylov; these are the names its comments use.
Names<field::Krylov> names_of(field::Krylov) {
  using enum field::Krylov;
  return {{kNone, "none"}, {kGmres, "gmres"}, {kBiCGStab, "bicgstab"}, {kCg, "cg"}};
}

Names<field::NeumannForm> names_of(field::NeumannForm) {
  using enum field::NeumannForm;
  return spelled({kMirror, kFace});
}

Names<plan::StreamlineTracer> names_of(plan::StreamlineTracer) {
  using enum plan::StreamlineTracer;
  return spelled({kFlux, kGradient});
}

Names<sense::MatcherKind> names_of(sense::MatcherKind) {
  using enum sense::MatcherKind;
  return spelled({kSad5, kSad1, kBm, kSgbm});
}

Names<sense::SupportWindows> names_of(sense::SupportWindows) {
  using enum sense::SupportWindows;
  return spelled({kFive, kOne});
}

Names<sense::Prefilter> names_of(sense::Prefilter) {
  using enum sense::Prefilter;
  return spelled({kXSobel, kNone});
}

/// cv::StereoSGBM's modes, as `harmex stereo -p sgbm.mode=` spells them.
Names<int> sgbm_modes() {
  return {{cv::StereoSGBM::MODE_SGBM, "sgbm"},
          {cv::StereoSGBM::MODE_HH, "hh"},
          {cv::StereoSGBM::MODE_SGBM_3WAY, "3way"},
          {cv::StereoSGBM::MODE_HH4, "hh4"}};
}

// --- Rows. `ref` is a generic lambda returning the member, so one expression serves the
// const read and the write. ------------------------------------------------------------------

template <class Ref>
using MemberOf = std::remove_cvref_t<std::invoke_result_t<Ref, RunConfig&>>;

template <class Ref>
Setting named_setting(const char* key, Ref ref, Names<MemberOf<Ref>> names) {
  Setting s;
  s.key = key;
  for (const auto& [value, name] : names) {
    s.expected += (s.expected.empty() ? "one of: " : ", ") + name;
    s.choices += (s.choices.empty() ? "" : " | ") + name;
  }
  s.get = [ref, names](const RunConfig& c) {
    for (const auto& [value, name] : names) {
      if (value == ref(c)) return name;
    }
    return std::string("?");  // a value no name spells: the loader will refuse it
  };
  s.set = [ref, names](RunConfig& c, const std::string& text) {
    for (const auto& [value, name] : names) {
      if (name == text) {
        ref(c) = value;
        return true;
      }
    }
    return false;
  };
  return s;
}

template <class Ref>
Setting setting(const char* key, Ref ref) {
  using T = MemberOf<Ref>;
  if constexpr (std::is_enum_v<T>) {
    return named_setting(key, ref, names_of(T{}));
  } else {
    Setting s;
    s.key = key;
    s.expected = expected_of(T{});
    s.get = [ref](const RunConfig& c) { return format_value(ref(c)); };
    s.set = [ref](RunConfig& c, const std::string& text) { return parse_value(text, ref(c)); };
    return s;
  }
}

// The key is the member path, spelled once: the macro makes it both the key's text and the
// member access, so the two cannot drift apart.
// clang-format off
#define HARMEX_KEY(path) setting(#path, [](auto& c) -> auto& { return c.path; })
#define HARMEX_NAMED_KEY(path, names) \
  named_setting(#path, [](auto& c) -> auto& { return c.path; }, names)
// A planner whose name is no identifier ("gain-field"): its section is spelled as the
// planner is (`--planner gain-field`, `planners.gain-field.kappa_per_m`), the member path
// after it once.
#define HARMEX_PLANNER_KEY(section, member, path) \
  setting(section "." #path, [](auto& c) -> auto& { return c.planners.member.path; })
// clang-format on

}  // namespace

// One row per key, by section (planners, explorer, camera, stereo, vo, faults) in the order the
// structs declare their members: a table, not logic, so it stays one list however long.
// Not keys: explorer.map.resolution_m and explorer.bounds (the world's); the nested
// matchers' own num_disparities (stereo.matcher.num_disparities overrides them); vo.depth
// (a VO run's depth is the stereo section's). The nearest-frontier planner has no settings;
// the frontier-tour leg's solver and streamline keys are those its flux path reads.
const std::vector<Setting>& settings() {
  static const std::vector<Setting> table = {
      HARMEX_KEY(planners.harmonic.solver.type),
      HARMEX_KEY(planners.harmonic.solver.neumann),
      HARMEX_KEY(planners.harmonic.solver.stop_rule),
      HARMEX_KEY(planners.harmonic.solver.tolerance),
      HARMEX_KEY(planners.harmonic.solver.max_relative_change),
      HARMEX_KEY(planners.harmonic.solver.max_iterations),
      HARMEX_KEY(planners.harmonic.solver.sor_omega),
      HARMEX_KEY(planners.harmonic.solver.threads),
      HARMEX_KEY(planners.harmonic.solver.parallel_min_unknowns),
      HARMEX_KEY(planners.harmonic.solver.multigrid.pre_smoothing),
      HARMEX_KEY(planners.harmonic.solver.multigrid.post_smoothing),
      HARMEX_KEY(planners.harmonic.solver.multigrid.smoother_omega),
      HARMEX_KEY(planners.harmonic.solver.multigrid.cycle_index),
      HARMEX_KEY(planners.harmonic.solver.multigrid.max_levels),
      HARMEX_KEY(planners.harmonic.solver.multigrid.coarsest_max_cells),
      HARMEX_KEY(planners.harmonic.solver.multigrid.linear_interpolation),
      HARMEX_KEY(planners.harmonic.solver.multigrid.krylov),
      HARMEX_KEY(planners.harmonic.solver.multigrid.cg.smoothing),
      HARMEX_KEY(planners.harmonic.solver.multigrid.cg.smoother_omega),
      HARMEX_KEY(planners.harmonic.solver.multigrid.cg.linear_interpolation),
      HARMEX_KEY(planners.harmonic.solver.multigrid.gmres_restart),
      HARMEX_KEY(planners.harmonic.solver.multigrid.switch_to_krylov_above),
      HARMEX_KEY(planners.harmonic.streamline.tracer),
      HARMEX_KEY(planners.harmonic.streamline.step_cells),
      HARMEX_KEY(planners.harmonic.streamline.gradient_floor),
      HARMEX_KEY(planners.harmonic.streamline.progress_window_steps),
      HARMEX_KEY(planners.harmonic.streamline.fallback_cells),
      HARMEX_KEY(planners.harmonic.streamline.max_fallbacks),
      HARMEX_KEY(planners.harmonic.streamline.max_steps),
      HARMEX_KEY(planners.harmonic.streamline.max_tightenings),
      HARMEX_KEY(planners.harmonic.streamline.tighten_factor),
      HARMEX_KEY(planners.harmonic.streamline.path_balance_ratio),
      HARMEX_KEY(planners.harmonic.warm_start),
      HARMEX_KEY(planners.frontier.candidates),
      HARMEX_KEY(planners.frontier.rays_w),
      HARMEX_KEY(planners.frontier.rays_h),
      HARMEX_KEY(planners.frontier.min_pitch_deg),
      HARMEX_KEY(planners.frontier.max_pitch_deg),
      HARMEX_KEY(planners.frontier.keep_goal),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, kappa_per_m),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, gain_exponent),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, clusters.max_extent_m),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, neumann),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, local_tolerance),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, relevance_ratio),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, max_cycles),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, min_resolved_phi),
      HARMEX_PLANNER_KEY("planners.gain-field", gain_field, replan_seen_fraction),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, clusters.max_extent_m),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, min_cluster_cells),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, heading_cost_m_per_rad),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, replan_seen_fraction),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, arrive_at_centre),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, tour.exact_max_nodes),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, tour.max_passes),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, solver.neumann),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, solver.tolerance),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, solver.max_iterations),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, streamline.max_tightenings),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, streamline.tighten_factor),
      HARMEX_PLANNER_KEY("planners.frontier-tour", frontier_tour, streamline.path_balance_ratio),
      HARMEX_KEY(explorer.scan_spacing_m),
      HARMEX_KEY(explorer.max_scans),
      HARMEX_KEY(explorer.time_limit_s),
      HARMEX_KEY(explorer.mode_2d),
      HARMEX_KEY(explorer.robot_radius_m),
      HARMEX_KEY(explorer.max_arrivals_per_target),
      HARMEX_KEY(explorer.give_up_radius_m),
      HARMEX_KEY(explorer.view_standoff_m),
      HARMEX_KEY(explorer.look_at_target),
      HARMEX_KEY(explorer.relocate_radius_m),
      HARMEX_KEY(explorer.plan_on_course),
      HARMEX_KEY(explorer.snapshot_every),
      HARMEX_KEY(explorer.record_scans),
      HARMEX_KEY(explorer.map.prob_hit),
      HARMEX_KEY(explorer.map.prob_miss),
      HARMEX_KEY(explorer.map.clamp_min),
      HARMEX_KEY(explorer.map.clamp_max),
      HARMEX_KEY(explorer.map.occupancy_threshold),
      HARMEX_KEY(explorer.map.discretize),
      HARMEX_KEY(explorer.map.min_clear_chord_fraction),
      HARMEX_KEY(camera.width),
      HARMEX_KEY(camera.height),
      HARMEX_KEY(camera.hfov_deg),
      HARMEX_KEY(camera.max_range_m),
      HARMEX_KEY(camera.depth_noise),
      HARMEX_KEY(camera.baseline_m),
      HARMEX_KEY(camera.stereo_width),
      HARMEX_KEY(camera.stereo_height),
      HARMEX_KEY(camera.image_noise_grey),
      HARMEX_KEY(stereo.matcher.kind),
      HARMEX_KEY(stereo.matcher.num_disparities),
      HARMEX_KEY(stereo.matcher.sad5.windows),
      HARMEX_KEY(stereo.matcher.sad5.window_width_px),
      HARMEX_KEY(stereo.matcher.sad5.window_height_px),
      HARMEX_KEY(stereo.matcher.sad5.corner_shift_x_px),
      HARMEX_KEY(stereo.matcher.sad5.corner_shift_y_px),
      HARMEX_KEY(stereo.matcher.sad5.prefilter),
      HARMEX_KEY(stereo.matcher.sad5.prefilter_cap),
      HARMEX_KEY(stereo.matcher.sad5.lr_tolerance_px),
      HARMEX_KEY(stereo.matcher.sad5.uniqueness_ratio_pct),
      HARMEX_KEY(stereo.matcher.sad5.min_texture),
      HARMEX_KEY(stereo.matcher.sad5.subpixel),
      HARMEX_KEY(stereo.matcher.bm.block_size_px),
      HARMEX_KEY(stereo.matcher.bm.prefilter_cap),
      HARMEX_KEY(stereo.matcher.bm.texture_threshold),
      HARMEX_KEY(stereo.matcher.bm.uniqueness_ratio_pct),
      HARMEX_KEY(stereo.matcher.bm.speckle_window_px),
      HARMEX_KEY(stereo.matcher.bm.speckle_range_px),
      HARMEX_KEY(stereo.matcher.bm.disp12_max_diff_px),
      HARMEX_KEY(stereo.matcher.sgbm.block_size_px),
      HARMEX_KEY(stereo.matcher.sgbm.p1),
      HARMEX_KEY(stereo.matcher.sgbm.p2),
      HARMEX_KEY(stereo.matcher.sgbm.prefilter_cap),
      HARMEX_KEY(stereo.matcher.sgbm.uniqueness_ratio_pct),
      HARMEX_KEY(stereo.matcher.sgbm.speckle_window_px),
      HARMEX_KEY(stereo.matcher.sgbm.speckle_range_px),
      HARMEX_KEY(stereo.matcher.sgbm.disp12_max_diff_px),
      HARMEX_NAMED_KEY(stereo.matcher.sgbm.mode, sgbm_modes()),
      HARMEX_KEY(stereo.noise_texture_factor),
      HARMEX_KEY(stereo.discontinuities.radius_px),
      HARMEX_KEY(stereo.discontinuities.jump_px),
      HARMEX_KEY(stereo.min_disparity_px),
      HARMEX_KEY(stereo.downsample),
      HARMEX_KEY(stereo.min_valid_fraction),
      HARMEX_KEY(stereo.max_block_spread),
      HARMEX_KEY(stereo.surface_bias_m),
      HARMEX_KEY(vo.vo.max_features),
      HARMEX_KEY(vo.vo.orb_levels),
      HARMEX_KEY(vo.vo.orb_scale_factor),
      HARMEX_KEY(vo.vo.fast_threshold),
      HARMEX_KEY(vo.vo.max_row_error_px),
      HARMEX_KEY(vo.vo.min_disparity_px),
      HARMEX_KEY(vo.vo.max_disparity_px),
      HARMEX_KEY(vo.vo.max_stereo_hamming),
      HARMEX_KEY(vo.vo.stereo_ratio),
      HARMEX_KEY(vo.vo.max_track_hamming),
      HARMEX_KEY(vo.vo.track_ratio),
      HARMEX_KEY(vo.vo.min_features),
      HARMEX_KEY(vo.vo.min_matches),
      HARMEX_KEY(vo.vo.min_inliers),
      HARMEX_KEY(vo.vo.ransac_iterations),
      HARMEX_KEY(vo.vo.ransac_reprojection_px),
      HARMEX_KEY(vo.vo.ransac_confidence),
      HARMEX_KEY(vo.vo.ransac_seed),
      HARMEX_KEY(vo.vo.max_translation_m),
      HARMEX_KEY(vo.vo.max_rotation_deg),
      HARMEX_KEY(vo.vo.odometry_max_error_m),
      HARMEX_KEY(vo.vo.odometry_max_error_deg),
      HARMEX_KEY(vo.vo.keyframe_translation_m),
      HARMEX_KEY(vo.vo.keyframe_rotation_deg),
      HARMEX_KEY(vo.vo.keyframe_inlier_ratio),
      HARMEX_KEY(vo.vo.window_keyframes),
      HARMEX_KEY(vo.vo.fixed_keyframes),
      HARMEX_KEY(vo.vo.huber_px),
      HARMEX_KEY(vo.vo.outlier_px),
      HARMEX_KEY(vo.vo.ba_max_iterations),
      HARMEX_KEY(vo.vo.motion_max_iterations),
      HARMEX_KEY(vo.vo.restart_after_failures),
      HARMEX_KEY(vo.pass_spacing_m),
      HARMEX_KEY(vo.pass_spacing_deg),
      HARMEX_KEY(vo.frame_interval_s),
      HARMEX_KEY(vo.odometry),
      HARMEX_KEY(vo.odometry_translation_noise),
      HARMEX_KEY(vo.odometry_rotation_noise),
      HARMEX_KEY(vo.odometry_seed),
      HARMEX_KEY(faults.depth_dropout),
      HARMEX_KEY(faults.depth_noise_m),
      HARMEX_KEY(faults.spurious),
      HARMEX_KEY(faults.pose_drift_m_per_m),
      HARMEX_KEY(faults.pose_drift_deg_per_m),
      HARMEX_KEY(faults.seed),
  };
  return table;
}

#undef HARMEX_PLANNER_KEY
#undef HARMEX_NAMED_KEY
#undef HARMEX_KEY

}  // namespace harmex::io::detail
