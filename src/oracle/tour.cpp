#include "harmex/oracle/tour.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/plan/astar.hpp"

namespace harmex::oracle {

void TourParams::validate() const {}

map::DenseGrid free_space_grid(const sim::GroundTruth& truth) {
  const double res = truth.resolution_m();
  map::DenseGrid grid(truth.dims(), truth.min_index().cast<double>() * res, res,
                      map::CellState::kOccupied);
  const Eigen::Vector3i& d = truth.dims();
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const map::CellIndex c(x, y, z);
        if (truth.flags(truth.min_index() + c) & sim::GroundTruth::kReachable) {
          grid.set(c, map::CellState::kFree);
        }
      }
    }
  }
  return grid;
}

std::vector<std::vector<double>> geodesic_distances(const map::DenseGrid& grid,
                                                    const std::vector<map::CellIndex>& cells,
                                                    const TourParams& params) {
  params.validate();
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t n = cells.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!grid.contains(cells[i]) || grid.state(cells[i]) != map::CellState::kFree) {
      throw InvalidArgument("tour: stop " + std::to_string(i) + " is not a free cell");
    }
  }
  struct Move {
    map::CellIndex d;
    double cost_m;
  };
  std::vector<Move> moves;
  const int zr = grid.is_2d() ? 0 : 1;
  for (int dz = -zr; dz <= zr; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int k = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (k == 0 || (!params.diagonal_moves && k > 1)) continue;
        moves.push_back({map::CellIndex(dx, dy, dz), grid.cell_m() * std::sqrt(double(k))});
      }
    }
  }
  // The moves each free cell allows, once for all the searches.
  std::vector<std::uint32_t> allowed(grid.size(), 0);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) != map::CellState::kFree) continue;
    const map::CellIndex c = grid.unlinear(i);
    for (std::size_t m = 0; m < moves.size(); ++m) {
      if (grid.contains(c + moves[m].d) && plan::can_step(grid, c, moves[m].d)) {
        allowed[i] |= std::uint32_t{1} << m;
      }
    }
  }
  // Where each stop lies, to stop a search once every stop is settled.
  std::vector<std::int32_t> stop_at(grid.size(), -1);
  for (std::size_t i = 0; i < n; ++i) stop_at[grid.linear(cells[i])] = static_cast<int>(i);

  std::vector<std::vector<double>> out(n, std::vector<double>(n, inf));
  std::vector<double> dist(grid.size());
  using Entry = std::pair<double, std::size_t>;
  for (std::size_t s = 0; s < n; ++s) {
    std::fill(dist.begin(), dist.end(), inf);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    const std::size_t src = grid.linear(cells[s]);
    dist[src] = 0.0;
    open.push({0.0, src});
    std::size_t settled_stops = 0;
    // Stops already known (duplicates of a cell count once each).
    std::vector<std::uint8_t> done(n, 0);
    while (!open.empty() && settled_stops < n) {
      const auto [g, i] = open.top();
      open.pop();
      if (g > dist[i]) continue;
      if (stop_at[i] >= 0) {
        for (std::size_t t = 0; t < n; ++t) {
          if (!done[t] && grid.linear(cells[t]) == i) {
            done[t] = 1;
            out[s][t] = g;
            ++settled_stops;
          }
        }
      }
      const map::CellIndex c = grid.unlinear(i);
      for (std::size_t m = 0; m < moves.size(); ++m) {
        if ((allowed[i] & (std::uint32_t{1} << m)) == 0) continue;
        const std::size_t j = grid.linear(c + moves[m].d);
        const double ng = g + moves[m].cost_m;
        if (ng < dist[j]) {
          dist[j] = ng;
          open.push({ng, j});
        }
      }
    }
  }
  // Symmetric by construction (every stop is free, so a move's test is the same both ways);
  // take the smaller of the two in case of rounding in the sums.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) out[i][j] = out[j][i] = std::min(out[i][j], out[j][i]);
  }
  return out;
}

namespace {

void check_matrix(const std::vector<std::vector<double>>& d) {
  for (const auto& row : d) {
    if (row.size() != d.size()) throw InvalidArgument("tour: the distance matrix is not square");
    for (double x : row) {
      if (!(std::isfinite(x) && x >= 0.0)) {
        throw InvalidArgument("tour: a distance is negative, NaN or infinite (a stop unreachable)");
      }
    }
  }
}

double path_length(const std::vector<std::vector<double>>& d, const std::vector<std::size_t>& p) {
  double s = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) s += d[p[k - 1]][p[k]];
  return s;
}

constexpr double kEps = 1e-9;

/// One improving 2-opt move (reverse p[i..j], 1 <= i < j), first found; true if applied.
bool two_opt(const std::vector<std::vector<double>>& d, std::vector<std::size_t>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double before = d[p[i - 1]][p[i]] + (j + 1 < n ? d[p[j]][p[j + 1]] : 0.0);
      const double after = d[p[i - 1]][p[j]] + (j + 1 < n ? d[p[i]][p[j + 1]] : 0.0);
      if (after < before - kEps) {
        std::reverse(p.begin() + static_cast<long>(i), p.begin() + static_cast<long>(j) + 1);
        return true;
      }
    }
  }
  return false;
}

/// One improving Or-opt move: the run p[i..i+len-1] (len 1-3) moved between p[k] and p[k+1]
/// (or after the last), as it is or reversed; first found; true if applied.
bool or_opt(const std::vector<std::vector<double>>& d, std::vector<std::size_t>& p) {
  const std::size_t n = p.size();
  for (std::size_t len = 1; len <= 3; ++len) {
    for (std::size_t i = 1; i + len <= n; ++i) {
      const std::size_t a = p[i - 1], first = p[i], last = p[i + len - 1];
      const bool at_end = i + len == n;
      const std::size_t b = at_end ? 0 : p[i + len];
      // Taking the run out joins a to b.
      const double removed = d[a][first] + (at_end ? 0.0 : d[last][b] - d[a][b]);
      for (std::size_t k = 0; k < n; ++k) {
        if (k + 1 >= i && k < i + len) continue;  // k in [i-1, i+len-1]: the same place
        const std::size_t u = p[k];
        const bool to_end = k + 1 == n;
        const std::size_t w = to_end ? 0 : p[k + 1];
        for (int rev = 0; rev < 2; ++rev) {
          const std::size_t head = rev ? last : first, tail = rev ? first : last;
          const double added = d[u][head] + (to_end ? 0.0 : d[tail][w] - d[u][w]);
          if (added < removed - kEps) {
            std::vector<std::size_t> run(p.begin() + static_cast<long>(i),
                                         p.begin() + static_cast<long>(i + len));
            if (rev) std::reverse(run.begin(), run.end());
            std::vector<std::size_t> q;
            q.reserve(n);
            for (std::size_t m = 0; m < n; ++m) {
              if (m >= i && m < i + len) continue;
              q.push_back(p[m]);
              if (m == k) q.insert(q.end(), run.begin(), run.end());
            }
            p.swap(q);
            return true;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace

double spanning_tree_weight(const std::vector<std::vector<double>>& d) {
  check_matrix(d);
  const std::size_t n = d.size();
  if (n < 2) return 0.0;
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> in(n, 0);
  best[0] = 0.0;
  double total = 0.0;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t u = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (!in[v] && (u == n || best[v] < best[u])) u = v;
    }
    in[u] = 1;
    total += best[u];
    for (std::size_t v = 0; v < n; ++v) {
      if (!in[v]) best[v] = std::min(best[v], d[u][v]);
    }
  }
  return total;
}

OpenTour solve_open_tour(const std::vector<std::vector<double>>& d) {
  check_matrix(d);
  OpenTour t;
  const std::size_t n = d.size();
  if (n == 0) return t;
  // Nearest neighbour from the start.
  std::vector<std::uint8_t> used(n, 0);
  t.order.push_back(0);
  used[0] = 1;
  for (std::size_t step = 1; step < n; ++step) {
    const std::size_t from = t.order.back();
    std::size_t next = n;
    for (std::size_t v = 0; v < n; ++v) {
      if (!used[v] && (next == n || d[from][v] < d[from][next])) next = v;
    }
    used[next] = 1;
    t.order.push_back(next);
  }
  t.nearest_neighbour_length = path_length(d, t.order);
  // Improve until neither kind of move helps; each move shortens the tour by more than kEps,
  // so this ends.
  for (;;) {
    if (two_opt(d, t.order) || or_opt(d, t.order)) {
      ++t.improving_moves;
      continue;
    }
    break;
  }
  t.length = path_length(d, t.order);
  t.lower_bound = spanning_tree_weight(d);
  return t;
}

}  // namespace harmex::oracle
