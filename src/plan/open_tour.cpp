#include "harmex/plan/open_tour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::plan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A move must gain more than this (relative to the tour) to count: no cycling on rounding.
constexpr double kGainEps = 1e-12;

// Held-Karp: best[mask][j] is the cheapest path from the start through the places in mask
// (bit k for place k + 1) ending at place j + 1.
OpenTour held_karp(const Eigen::MatrixXd& c, int n) {
  const std::size_t full = (std::size_t{1} << n) - 1;
  std::vector<double> best((full + 1) * n, kInf);
  std::vector<int> from((full + 1) * n, -1);
  for (int j = 0; j < n; ++j) best[(std::size_t{1} << j) * n + j] = c(0, j + 1);
  for (std::size_t mask = 1; mask <= full; ++mask) {
    for (int j = 0; j < n; ++j) {
      const double here = best[mask * n + j];
      if (!(mask >> j & 1) || here == kInf) continue;
      for (int k = 0; k < n; ++k) {
        if (mask >> k & 1) continue;
        const std::size_t next = mask | (std::size_t{1} << k);
        const double v = here + c(j + 1, k + 1);
        if (v < best[next * n + k]) {
          best[next * n + k] = v;
          from[next * n + k] = j;
        }
      }
    }
  }
  OpenTour t;
  t.exact = true;
  int end = 0;
  for (int j = 1; j < n; ++j) {
    if (best[full * n + j] < best[full * n + end]) end = j;
  }
  t.cost = best[full * n + end];
  std::size_t mask = full;
  for (int j = end; j >= 0;) {
    t.order.insert(t.order.begin(), j + 1);
    const int prev = from[mask * n + j];
    mask &= ~(std::size_t{1} << j);
    j = prev;
  }
  return t;
}

std::vector<int> nearest_neighbour(const Eigen::MatrixXd& c, int n) {
  std::vector<int> order;
  std::vector<char> used(n + 1, 0);
  int at = 0;
  for (int step = 0; step < n; ++step) {
    int next = -1;
    for (int j = 1; j <= n; ++j) {
      if (!used[j] && (next < 0 || c(at, j) < c(at, next))) next = j;
    }
    used[next] = 1;
    order.push_back(next);
    at = next;
  }
  return order;
}

// The best improving 2-opt move (reverse order[i..j]); true if one was applied.
bool two_opt(const Eigen::MatrixXd& c, std::vector<int>& order, double& cost) {
  const int n = static_cast<int>(order.size());
  double best_gain = kGainEps * (1.0 + cost);
  int bi = -1, bj = -1;
  for (int i = 0; i < n; ++i) {
    const int before = i == 0 ? 0 : order[i - 1];
    double inner_fwd = 0.0, inner_rev = 0.0;  // the stretch i..j forwards and reversed
    for (int j = i + 1; j < n; ++j) {
      inner_fwd += c(order[j - 1], order[j]);
      inner_rev += c(order[j], order[j - 1]);
      const double after_old = j + 1 < n ? c(order[j], order[j + 1]) : 0.0;
      const double after_new = j + 1 < n ? c(order[i], order[j + 1]) : 0.0;
      const double old_cost = c(before, order[i]) + inner_fwd + after_old;
      const double new_cost = c(before, order[j]) + inner_rev + after_new;
      if (old_cost - new_cost > best_gain) {
        best_gain = old_cost - new_cost;
        bi = i;
        bj = j;
      }
    }
  }
  if (bi < 0) return false;
  std::reverse(order.begin() + bi, order.begin() + bj + 1);
  cost = tour_cost(c, order);
  return true;
}

// The best improving Or-opt move: the stretch of len places at i moved, unreversed, to
// another position; true if one was applied. Costs by difference: cutting the stretch out
// saves c(u, first) + c(last, v) - c(u, v) around it; putting it between p and q costs
// c(p, first) + c(last, q) - c(p, q) (no q at the end of the open path, no saving there).
bool or_opt(const Eigen::MatrixXd& c, std::vector<int>& order, double& cost) {
  const int n = static_cast<int>(order.size());
  double best_gain = kGainEps * (1.0 + cost);
  int best_i = -1, best_len = 0, best_at = 0;
  for (int len = 1; len <= 3 && len < n; ++len) {
    for (int i = 0; i + len <= n; ++i) {
      const int first = order[i], last = order[i + len - 1];
      const int u = i == 0 ? 0 : order[i - 1];
      const bool has_v = i + len < n;
      const int v = has_v ? order[i + len] : -1;
      const double cut = c(u, first) + (has_v ? c(last, v) - c(u, v) : 0.0);
      // The remaining tour, start included: position k joins rest(k - 1) and rest(k).
      const auto rest = [&](int k) { return k == 0 ? 0 : order[k - 1 < i ? k - 1 : k - 1 + len]; };
      const int rest_n = n - len;
      for (int at = 0; at <= rest_n; ++at) {
        if (at == i) continue;  // where it was
        const int p = rest(at);
        const bool has_q = at < rest_n;
        const double put = c(p, first) + (has_q ? c(last, rest(at + 1)) - c(p, rest(at + 1)) : 0.0);
        const double gain = cut - put;
        if (gain > best_gain) {
          best_gain = gain;
          best_i = i;
          best_len = len;
          best_at = at;
        }
      }
    }
  }
  if (best_i < 0) return false;
  std::vector<int> stretch(order.begin() + best_i, order.begin() + best_i + best_len);
  order.erase(order.begin() + best_i, order.begin() + best_i + best_len);
  order.insert(order.begin() + best_at, stretch.begin(), stretch.end());
  cost = tour_cost(c, order);
  return true;
}

}  // namespace

void OpenTourParams::validate() const {
  if (exact_max_nodes < 0 || exact_max_nodes > 16) {
    throw InvalidArgument("open tour: exact_max_nodes must be in 0..16, got " +
                          std::to_string(exact_max_nodes));
  }
  if (max_passes < 0) {
    throw InvalidArgument("open tour: max_passes must be >= 0, got " + std::to_string(max_passes));
  }
}

double tour_cost(const Eigen::MatrixXd& cost, const std::vector<int>& order) {
  double sum = 0.0;
  int at = 0;
  for (const int j : order) {
    sum += cost(at, j);
    at = j;
  }
  return sum;
}

OpenTour open_tour(const Eigen::MatrixXd& cost, const OpenTourParams& params) {
  params.validate();
  if (cost.rows() != cost.cols() || cost.rows() < 1) {
    throw InvalidArgument("open tour: the cost matrix must be square with the start in row 0");
  }
  const int n = static_cast<int>(cost.rows()) - 1;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      if (i != j && !(std::isfinite(cost(i, j)) && cost(i, j) >= 0.0)) {
        throw InvalidArgument("open tour: cost(" + std::to_string(i) + ", " + std::to_string(j) +
                              ") is negative or not finite");
      }
    }
  }
  if (n == 0) return OpenTour{{}, 0.0, true};
  if (n <= params.exact_max_nodes) return held_karp(cost, n);
  OpenTour t;
  t.order = nearest_neighbour(cost, n);
  t.cost = tour_cost(cost, t.order);
  for (int pass = 0; pass < params.max_passes; ++pass) {
    const bool improved = two_opt(cost, t.order, t.cost) || or_opt(cost, t.order, t.cost);
    if (!improved) break;
  }
  return t;
}

}  // namespace harmex::plan
