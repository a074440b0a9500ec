// The order in which to visit a set of places from a start: an open asymmetric travelling
// salesman path over a cost matrix (FUEL's global tour, Zhou et al. RA-L 2021, which LKH
// solves with a zero-cost return column; here the open path directly). Exact by Held-Karp
// dynamic programming (O(2^n n^2)) up to exact_max_nodes places, else nearest neighbour
// improved by 2-opt (a reversed stretch, its cost recomputed: the costs may be asymmetric)
// and Or-opt (a stretch of one to three places moved elsewhere, unreversed) until no move
// improves; deterministic (the first best move, scanned in order).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace harmex::plan {

struct OpenTourParams {
  /// Places (the start not counted) up to which the order is exact; 0..16. 12 places take
  /// about 0.6 M steps.
  int exact_max_nodes = 12;
  /// Improvement passes of the heuristic at most (each scans every 2-opt and Or-opt move).
  int max_passes = 100;
  /// Throws InvalidArgument naming the field.
  void validate() const;
};

struct OpenTour {
  std::vector<int> order;  ///< the places 1..n in visiting order (matrix indices)
  double cost = 0.0;       ///< cost(0, order[0]) + sum cost(order[k], order[k + 1])
  bool exact = false;      ///< found by Held-Karp (optimal)
};

/// The tour over an (n + 1) x (n + 1) matrix whose row and column 0 are the start: cost(i, j)
/// is the cost from i to j, finite and >= 0 off the diagonal (the diagonal is not read).
/// Throws InvalidArgument for a non-square matrix or a negative or non-finite cost.
OpenTour open_tour(const Eigen::MatrixXd& cost, const OpenTourParams& params = {});

/// The cost of visiting `order` from the start (row 0).
double tour_cost(const Eigen::MatrixXd& cost, const std::vector<int>& order);

}  // namespace harmex::plan
