#include "harmex/oracle/oracle.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "harmex/core/error.hpp"

namespace harmex::oracle {

void OracleParams::validate() const {
  candidates.validate();
  visibility.validate();
  cover.validate();
  tour.validate();
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

OracleResult run_oracle(const sim::World& world, const sim::GroundTruth& truth,
                        const sim::StartPose& start, const OracleParams& params) {
  params.validate();
  const Clock::time_point t0 = Clock::now();
  const Eigen::Vector3d& s = start.position;
  const Eigen::Vector3i start_cell = truth.index_of(s);
  if (!s.allFinite() || (truth.flags(start_cell) & sim::GroundTruth::kReachable) == 0) {
    std::ostringstream m;
    m << "oracle: the start (" << s.x() << ", " << s.y() << ", " << s.z()
      << ") is not in the world's reachable free space";
    throw InvalidArgument(m.str());
  }
  const double start_pitch = truth.is_2d() ? 0.0 : start.pitch_deg;
  OracleResult r;

  // Candidates.
  Clock::time_point t = Clock::now();
  const std::vector<ViewPose> views = candidate_views(truth, s, params.candidates);
  r.candidates = views.size();
  const std::size_t per_position = candidate_yaws_deg(params.candidates).size() *
                                   candidate_pitches_deg(params.candidates, truth.is_2d()).size();
  r.candidate_positions = per_position > 0 ? views.size() / per_position : 0;
  r.time.candidates_s = seconds_since(t);

  // Visibility.
  t = Clock::now();
  const SurfaceCells cells(truth);
  r.surface_cells = cells.size();
  const ViewCaster caster(world, truth, cells, world.spec().camera,
                          params.visibility.ray_stride_px);
  Visibility vis = compute_visibility(caster, views, params.visibility);
  std::vector<std::uint32_t> start_seen;
  if (params.start_scan) start_seen = caster.cells_seen(s, start.yaw_deg, start_pitch);
  r.rays_cast = vis.rays_cast + (params.start_scan ? caster.rays_per_view() : 0);
  for (const auto& seen : vis.seen) r.candidates_seeing += seen.empty() ? 0 : 1;

  // The target: cells some candidate sees and the start scan does not, renumbered 0..n-1.
  std::vector<std::uint8_t> by_start(cells.size(), 0);
  for (std::uint32_t id : start_seen) by_start[id] = 1;
  std::vector<std::int32_t> target_id(cells.size(), -1);
  std::size_t n = 0;
  for (std::size_t id = 0; id < cells.size(); ++id) {
    const bool observable = vis.seen_by[id] > 0 || by_start[id] != 0;
    if (!observable) {
      ++r.unobservable_cells;
      r.unobservable.push_back(cells.cell(id));
    } else if (!by_start[id]) {
      target_id[id] = static_cast<std::int32_t>(n++);
    }
  }
  r.observable_cells = r.surface_cells - r.unobservable_cells;
  r.start_scan_cells = start_seen.size();
  std::vector<std::size_t> seen_count(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    seen_count[v] = vis.seen[v].size();
    std::vector<std::uint32_t> mapped;
    mapped.reserve(vis.seen[v].size());
    for (std::uint32_t id : vis.seen[v]) {
      if (target_id[id] >= 0) mapped.push_back(static_cast<std::uint32_t>(target_id[id]));
    }
    vis.seen[v].swap(mapped);  // ids ascend in both numberings
  }
  r.time.visibility_s = seconds_since(t);

  // The set cover.
  t = Clock::now();
  r.cover = solve_cover(vis.seen, n, r.start_scan_cells, params.cover);
  r.covered_cells = r.start_scan_cells + r.cover.covered;
  r.time.cover_s = seconds_since(t);

  // The tour: the start, then each cell holding chosen views once.
  t = Clock::now();
  std::vector<map::CellIndex> stops{start_cell - truth.min_index()};
  std::vector<std::vector<std::size_t>> views_at;  // per stop after the start
  for (std::size_t v : r.cover.chosen) {
    const map::CellIndex c = views[v].cell - truth.min_index();
    const auto it = std::find(stops.begin() + 1, stops.end(), c);
    if (it == stops.end()) {
      stops.push_back(c);
      views_at.push_back({v});
    } else {
      views_at[static_cast<std::size_t>(it - stops.begin()) - 1].push_back(v);
    }
  }
  const map::DenseGrid grid = free_space_grid(truth);
  std::vector<std::vector<double>> d = geodesic_distances(grid, stops, params.tour);
  // From the start's own position to its cell's view position (the centre; in 2D in the
  // explorer's plane): every path leaves the start by exactly one leg.
  Eigen::Vector3d start_view = truth.center(start_cell);
  if (truth.is_2d()) start_view.z() = s.z();
  const double offset_m = (s - start_view).norm();
  for (std::size_t j = 1; j < stops.size(); ++j) {
    d[0][j] += offset_m;
    d[j][0] += offset_m;
  }
  const OpenTour tour = solve_open_tour(d);
  r.tour_length_m = tour.length;
  r.tour_lower_bound_m = tour.lower_bound;
  r.nearest_neighbour_length_m = tour.nearest_neighbour_length;
  std::vector<std::uint8_t> seen(n, 0);
  double path = 0.0;
  for (std::size_t k = 1; k < tour.order.size(); ++k) {
    path += d[tour.order[k - 1]][tour.order[k]];
    for (std::size_t v : views_at[tour.order[k] - 1]) {
      OracleView ov;
      ov.pose = views[v];
      ov.cells_seen = seen_count[v];
      for (std::uint32_t e : vis.seen[v]) {
        ov.new_cells += seen[e] ? 0 : 1;
        seen[e] = 1;
      }
      ov.path_m = path;
      r.views.push_back(ov);
    }
  }
  r.time.tour_s = seconds_since(t);
  r.time.total_s = seconds_since(t0);
  return r;
}

}  // namespace harmex::oracle
