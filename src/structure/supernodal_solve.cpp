#include "supernodal_solve.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

extern "C" {
// BLAS (OpenBLAS, linked by the structure module for CHOLMOD): Fortran interfaces.
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
}

namespace dodeca::structure::detail {

SupernodalSolver::SupernodalSolver(const cholmod_factor& f) {
  if (f.is_super == 0 || f.is_ll == 0 || f.itype != CHOLMOD_INT || f.xtype != CHOLMOD_REAL || f.dtype != CHOLMOD_DOUBLE)
    throw std::logic_error("SupernodalSolver: needs a real, int-indexed supernodal LL' factor");
  n_ = static_cast<int>(f.n);
  nsuper_ = static_cast<int>(f.nsuper);
  super_ = static_cast<const int*>(f.super);
  pi_ = static_cast<const int*>(f.pi);
  px_ = static_cast<const int*>(f.px);
  s_ = static_cast<const int*>(f.s);
  perm_ = static_cast<const int*>(f.Perm);
  x_ = static_cast<const double*>(f.x);
  super_of_.resize(static_cast<std::size_t>(n_));
  parent_.assign(static_cast<std::size_t>(nsuper_), -1);
  iperm_.resize(static_cast<std::size_t>(n_));
  for (int s = 0; s < nsuper_; ++s) {
    for (int j = super_[s]; j < super_[s + 1]; ++j) super_of_[static_cast<std::size_t>(j)] = s;
    max_rows_ = std::max(max_rows_, pi_[s + 1] - pi_[s]);
  }
  // The parent of a supernode holds its first row below the diagonal block.
  for (int s = 0; s < nsuper_; ++s) {
    const int nscol = super_[s + 1] - super_[s], nsrow = pi_[s + 1] - pi_[s];
    if (nsrow > nscol) parent_[static_cast<std::size_t>(s)] = super_of_[static_cast<std::size_t>(s_[pi_[s] + nscol])];
  }
  for (int p = 0; p < n_; ++p) iperm_[static_cast<std::size_t>(perm_ != nullptr ? perm_[p] : p)] = p;
  if (perm_ == nullptr) perm_ = iperm_.data();  // natural ordering: the identity either way
}

void SupernodalSolver::begin(Workspace& w, int k) const {
  w.k = k;
  w.y.assign(static_cast<std::size_t>(k) * static_cast<std::size_t>(n_), 0.0);
  w.reached.assign(static_cast<std::size_t>(nsuper_), 0);
  w.panel.resize(static_cast<std::size_t>(k) * static_cast<std::size_t>(max_rows_));
}

void SupernodalSolver::set(Workspace& w, int q, int p, double v) const {
  w.y[static_cast<std::size_t>(q) + static_cast<std::size_t>(w.k) * static_cast<std::size_t>(p)] = v;
  for (int s = super_of_[static_cast<std::size_t>(p)]; s >= 0 && w.reached[static_cast<std::size_t>(s)] == 0;
       s = parent_[static_cast<std::size_t>(s)])
    w.reached[static_cast<std::size_t>(s)] = 1;
}

void SupernodalSolver::solve(Workspace& w) const {
  const int k = w.k;
  const std::size_t ks = static_cast<std::size_t>(k);
  const double one = 1.0, minus_one = -1.0, zero = 0.0;
  double* y = w.y.data();
  double* panel = w.panel.data();
  // Forward, L Z = B, transposed: Zᵀ Lᵀ = Bᵀ on the k × n panel, supernodes in elimination order.
  for (int s = 0; s < nsuper_; ++s) {
    if (w.reached[static_cast<std::size_t>(s)] == 0) continue;  // its rows are still zero
    const int k1 = super_[s], nscol = super_[s + 1] - k1, nsrow = pi_[s + 1] - pi_[s], below = nsrow - nscol;
    const double* Ls = x_ + px_[s];
    double* y1 = y + ks * static_cast<std::size_t>(k1);
    dtrsm_("R", "L", "T", "N", &k, &nscol, &one, Ls, &nsrow, y1, &k);
    if (below > 0) {
      dgemm_("N", "T", &k, &below, &nscol, &one, y1, &k, Ls + nscol, &nsrow, &zero, panel, &k);
      const int* rows = s_ + pi_[s] + nscol;
      for (int i = 0; i < below; ++i) {
        double* yr = y + ks * static_cast<std::size_t>(rows[i]);
        const double* t = panel + ks * static_cast<std::size_t>(i);
        for (int q = 0; q < k; ++q) yr[q] -= t[q];
      }
    }
  }
  // Backward, Lᵀ X = Z, transposed: Xᵀ L = Zᵀ, supernodes in reverse order (all of them).
  for (int s = nsuper_ - 1; s >= 0; --s) {
    const int k1 = super_[s], nscol = super_[s + 1] - k1, nsrow = pi_[s + 1] - pi_[s], below = nsrow - nscol;
    const double* Ls = x_ + px_[s];
    double* y1 = y + ks * static_cast<std::size_t>(k1);
    if (below > 0) {
      const int* rows = s_ + pi_[s] + nscol;
      for (int i = 0; i < below; ++i)
        std::memcpy(panel + ks * static_cast<std::size_t>(i), y + ks * static_cast<std::size_t>(rows[i]),
                    sizeof(double) * ks);
      dgemm_("N", "N", &k, &nscol, &below, &minus_one, panel, &k, Ls + nscol, &nsrow, &one, y1, &k);
    }
    dtrsm_("R", "L", "N", "N", &k, &nscol, &one, Ls, &nsrow, y1, &k);
  }
}

}  // namespace dodeca::structure::detail
