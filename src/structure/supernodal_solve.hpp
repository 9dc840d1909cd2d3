#pragma once
/// @file Multi-right-hand-side solves with a CHOLMOD supernodal LLᵀ factor, for right-hand sides
/// that are sparse (a member's load touches two joints; σ2's rows, eq. (31), need one such solve
/// per member): the forward solve visits only the supernodes on the paths from the right-hand
/// sides' rows to the root of the supernodal elimination tree, the backward solve all of them.
///
/// Why not cholmod_solve2: it keeps the right-hand sides column-major, so every supernode gathers
/// and scatters its rows with a stride of n, and its forward solve runs over every supernode. Here
/// the k right-hand sides of one row are contiguous (a k × n column-major workspace), the dense
/// kernels are BLAS dtrsm / dgemm on k × (supernode) panels, and the forward solve skips the
/// supernodes no right-hand side reaches (about two thirds of the factor for one member's load in
/// a 1000-module frame). Same factor, same arithmetic: results agree with cholmod_solve2 to
/// rounding (tested).

#include <cholmod.h>

#include <vector>

namespace dodeca::structure::detail {

class SupernodalSolver {
 public:
  /// `factor` must be supernodal LLᵀ (is_super, is_ll) and outlive the solver; it is only read,
  /// so one solver serves every thread, each with its own Workspace.
  explicit SupernodalSolver(const cholmod_factor& factor);

  /// Row of the permuted system that holds row `r` of the original one (L Lᵀ = P A Pᵀ).
  [[nodiscard]] int permuted_row(int r) const noexcept { return iperm_[static_cast<std::size_t>(r)]; }
  /// Original row of permuted row `p`.
  [[nodiscard]] int original_row(int p) const noexcept { return perm_[p]; }

  /// Per-thread scratch: the solution panel and the marks of the supernodes reached.
  struct Workspace {
    int k = 0;
    std::vector<double> y;        ///< k × n, column-major: y[q + k p] is right-hand side q at permuted row p
    std::vector<char> reached;    ///< per supernode: some right-hand side is non-zero there in the forward solve
    std::vector<double> panel;    ///< k × (largest supernode row count)
  };

  /// Clears `w` for `k` right-hand sides (all zero, nothing reached).
  void begin(Workspace& w, int k) const;
  /// Sets right-hand side q at permuted row p to v and marks the path from p to the root.
  void set(Workspace& w, int q, int p, double v) const;
  /// Overwrites w.y with A⁻¹ B (permuted rows), B being what was set.
  void solve(Workspace& w) const;

 private:
  int n_ = 0, nsuper_ = 0, max_rows_ = 0;
  const int* super_ = nullptr;  ///< first column of each supernode (nsuper + 1)
  const int* pi_ = nullptr;     ///< row-index pointers of each supernode into s_
  const int* px_ = nullptr;     ///< value pointers of each supernode into x_
  const int* s_ = nullptr;      ///< row indices
  const int* perm_ = nullptr;   ///< fill-reducing permutation
  const double* x_ = nullptr;   ///< factor values, each supernode column-major (nsrow × nscol)
  std::vector<int> super_of_;   ///< column -> supernode
  std::vector<int> parent_;     ///< supernodal elimination tree
  std::vector<int> iperm_;
};

}  // namespace dodeca::structure::detail
