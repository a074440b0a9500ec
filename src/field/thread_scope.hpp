// OpenMP's thread count for the scope of a solve (the solvers of solve.cpp and
// screened_solve.cpp): set on entry where a count is given, restored on exit.
#pragma once

#include <omp.h>

namespace harmex::field::detail {

class ThreadScope {
 public:
  explicit ThreadScope(int threads) : previous_(omp_get_max_threads()) {
    if (threads > 0) omp_set_num_threads(threads);
  }
  ~ThreadScope() { omp_set_num_threads(previous_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

}  // namespace harmex::field::detail
