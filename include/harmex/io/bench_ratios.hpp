// Paired comparisons of the bench's planners: every planner runs from the same starts with
// the same seeds, so the runs pair up, and the per-pair ratio (harmonic's path over
// frontier's from the same start) removes the spread that the start itself causes. Its
// mean comes with a seeded 95 % percentile bootstrap interval over the pairs.
//
//   ratios.csv   world, planner_a, planner_b, metric, pairs, mean, ci_low, ci_high,
//                a_smaller, unpaired
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "harmex/io/bench_tables.hpp"

namespace harmex::io {

/// The mean of `values` and a percentile bootstrap interval for it.
struct BootstrapInterval {
  double mean = NAN;
  double low = NAN;
  double high = NAN;
};

struct BootstrapParams {
  int resamples = 4000;    ///< resamples of the values, with replacement
  double level = 0.95;     ///< the interval's coverage, in (0, 1)
  std::uint64_t seed = 0;  ///< the same seed gives the same interval
  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// NaNs for no values; [v, v] for one value or all equal.
BootstrapInterval bootstrap_mean(const std::vector<double>& values, const BootstrapParams& params);

/// Planner a's metric over planner b's, run by run, for one world (or every world pooled:
/// world "all").
struct PairedRatio {
  std::string world;
  std::string planner_a, planner_b;
  std::string metric;  ///< table.csv's metric name, e.g. path_length_m
  std::size_t pairs = 0;
  BootstrapInterval ratio;
  std::size_t a_smaller = 0;  ///< pairs where a's value is below b's
  /// Runs of a or b that found no partner ending `complete`: left out, and counted.
  std::size_t unpaired = 0;
};

/// The ratios of every pair of spec.planners (a before b in their order) for path length
/// and scans, per world, then pooled over the worlds if there are several. Two runs pair if
/// they share world, start pose (metrics.json's start) and seed, and both ended `complete`
/// (a run cut short has a short path for the wrong reason).
std::vector<PairedRatio> paired_ratios(const BenchTableSpec& spec,
                                       const std::vector<BenchRun>& runs, std::uint64_t seed);

/// table.md's "Paired ratios" section (empty if there is one planner).
std::string ratios_markdown(const std::vector<PairedRatio>& ratios);

/// ratios.csv's content.
std::string ratios_csv(const std::vector<PairedRatio>& ratios);

}  // namespace harmex::io
