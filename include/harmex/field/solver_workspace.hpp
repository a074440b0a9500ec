// Memory that harmonic-field solves reuse. A solve needs about a dozen arrays the size of
// the domain (the operator, the multigrid levels, the iterate and residual, GMRES's basis);
// on a virtual machine a first touch of fresh memory costs 10-20 us per 4 KiB page, more
// than the sweep that fills it, so a planner that solves at every scan (section II's loop)
// keeps one workspace and passes it to every solve. A workspace changes no result: a solve
// with one, whatever it solved before, returns bit for bit what a solve without one does.
// Not thread-safe: one solve at a time per workspace.
#pragma once

#include <cstddef>
#include <memory>

namespace harmex::field {

namespace detail {
struct WorkspaceData;
struct WorkspaceAccess;
}  // namespace detail

class SolverWorkspace {
 public:
  SolverWorkspace();
  ~SolverWorkspace();
  SolverWorkspace(SolverWorkspace&&) noexcept;
  SolverWorkspace& operator=(SolverWorkspace&&) noexcept;
  SolverWorkspace(const SolverWorkspace&) = delete;
  SolverWorkspace& operator=(const SolverWorkspace&) = delete;

  /// Bytes the workspace holds (capacity of its arrays).
  std::size_t reserved_bytes() const;
  /// Frees everything (the next solve starts from fresh memory).
  void release();

 private:
  friend struct detail::WorkspaceAccess;
  std::unique_ptr<detail::WorkspaceData> data_;
};

}  // namespace harmex::field
