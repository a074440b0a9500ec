// Private: what a SolverWorkspace holds. Every array is rebuilt in place by the next solve
// (assign, clear, Buffer::view), so a solve on a same-sized or smaller problem touches no
// fresh page, and one on a bigger problem only the pages it adds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "field/multigrid.hpp"
#include "field/operator.hpp"
#include "harmex/field/solver_workspace.hpp"

namespace harmex::field::detail {

struct WorkspaceData {
  std::vector<int> index;  // field cell -> unknown (build_operator)
  DomainOperator op;
  Multigrid mg;
  Buffer x, r, previous, probe;  // the iterate, its residual, Eq. (10)'s copies
  // GMRES: the Krylov basis, its preconditioned images and two work vectors.
  std::vector<Buffer> krylov_v, krylov_z;
  Buffer w, before;
  // CG: the search direction and the preconditioned residual (A p goes in w).
  Buffer cg_p, cg_z;
  // Scratch of the exploration problem's flood and of the Dirichlet reachability check.
  std::vector<map::CellIndex> queue;
  std::vector<std::uint8_t> seen;
  std::vector<int> stack;

  std::size_t reserved_bytes() const;
};

/// The data behind a workspace (the public class keeps it opaque); a moved-from workspace
/// gets fresh data.
struct WorkspaceAccess {
  static WorkspaceData& data(SolverWorkspace& ws) {
    if (!ws.data_) ws.data_ = std::make_unique<WorkspaceData>();
    return *ws.data_;
  }
};

}  // namespace harmex::field::detail
