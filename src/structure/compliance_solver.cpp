#include "dodeca/structure/compliance_solver.hpp"

#include <cholmod.h>

#include <Eigen/SparseCholesky>
#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numeric>
#include <thread>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dodeca/worker_pool.hpp"
#include "supernodal_solve.hpp"

namespace dodeca::structure {

const char* to_string(SparseBackend b) noexcept {
  switch (b) {
    case SparseBackend::kCholmod: return "cholmod";
    case SparseBackend::kEigenLdlt: return "eigen-simplicial-ldlt";
  }
  return "unknown";
}

std::string ComplianceOptions::validate() const {
  if (!std::isfinite(mechanism_rcond) || mechanism_rcond <= 0.0 || mechanism_rcond >= 1.0) {
    std::ostringstream os;
    os << "compliance.mechanism_rcond: must be in (0, 1), got " << mechanism_rcond;
    return os.str();
  }
  if (pin_joint < -1) return "compliance.pin_joint: must be -1 (auto) or a joint index, got " + std::to_string(pin_joint);
  return {};
}

namespace {
/// A CHOLMOD view of the first `cols` columns of a column-major matrix with `rows` rows (no copy).
cholmod_dense dense_view(MatrixX& m, int rows, int cols) {
  cholmod_dense d{};
  d.nrow = static_cast<std::size_t>(rows);
  d.ncol = static_cast<std::size_t>(cols);
  d.nzmax = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  d.d = static_cast<std::size_t>(m.rows());
  d.x = m.data();
  d.z = nullptr;
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}
}  // namespace

/// What a factorisation reports: whether the reduced matrix is positive definite, where it is not,
/// and the reciprocal condition estimate and factor size when it is.
struct FactorOutcome {
  bool not_pd = false;
  int bad_col = -1;  ///< reduced column of the failing pivot, -1 when unknown
  double rcond = 0.0;
  long nnz = 0;
  std::string failure;  ///< non-empty when the library itself failed (not a mechanism)
};

struct CompliancePseudoInverse::Impl {
  SparseBackend backend = SparseBackend::kCholmod;
  cholmod_common common{};
  cholmod_factor* L = nullptr;
  bool started = false;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt;
  SparseMatrix Krr;  ///< lower triangle of the reduced matrix (CHOLMOD reads it in place)

  ~Impl() {
    if (started) {
      if (L != nullptr) cholmod_free_factor(&L, &common);
      cholmod_finish(&common);
    }
  }

  /// Supernodal Cholesky of Krr by CHOLMOD (reads Krr in place, no copy).
  FactorOutcome factor_cholmod() {
    FactorOutcome out;
    cholmod_start(&common);
    started = true;
    common.print = 0;  // the library never prints
    common.error_handler = nullptr;
    common.quick_return_if_not_posdef = 1;
    const auto nr = static_cast<std::size_t>(Krr.rows());
    cholmod_sparse A{};
    A.nrow = nr;
    A.ncol = nr;
    A.nzmax = static_cast<std::size_t>(Krr.nonZeros());
    A.p = Krr.outerIndexPtr();
    A.i = Krr.innerIndexPtr();
    A.nz = nullptr;
    A.x = Krr.valuePtr();
    A.z = nullptr;
    A.stype = -1;  // lower triangle stored
    A.itype = CHOLMOD_INT;
    A.xtype = CHOLMOD_REAL;
    A.dtype = CHOLMOD_DOUBLE;
    A.sorted = 1;
    A.packed = 1;
    L = cholmod_analyze(&A, &common);
    if (L == nullptr) {
      out.failure = "structure: CHOLMOD analysis failed (status " + std::to_string(common.status) + ")";
      return out;
    }
    cholmod_factorize(&A, L, &common);
    if (common.status == CHOLMOD_NOT_POSDEF || L->minor < nr) {
      out.not_pd = true;
      out.bad_col = static_cast<int>(L->minor);
    } else if (common.status < CHOLMOD_OK) {
      out.failure = "structure: CHOLMOD factorisation failed (status " + std::to_string(common.status) + ")";
    } else {
      out.rcond = cholmod_rcond(L, &common);
      out.nnz = static_cast<long>(common.lnz);
    }
    return out;
  }

  /// Eigen's simplicial LDLᵀ of Krr; the pivot ratio stands in for the reciprocal condition.
  FactorOutcome factor_ldlt() {
    FactorOutcome out;
    ldlt.compute(Krr);
    if (ldlt.info() != Eigen::Success) {
      out.not_pd = true;
      return out;
    }
    const VectorX D = ldlt.vectorD();
    Eigen::Index imin = 0;
    const double min_pivot = D.minCoeff(&imin);
    const double max_pivot = D.cwiseAbs().maxCoeff();
    if (!(min_pivot > 0.0)) {
      out.not_pd = true;
      out.bad_col = static_cast<int>(imin);
    } else {
      out.rcond = min_pivot / max_pivot;
    }
    out.nnz = static_cast<long>(ldlt.matrixL().nestedExpression().nonZeros()) + Krr.rows();
    return out;
  }
};

namespace {
/// Auto pin: the joint nearest the centroid. The translational rows of the rotation modes at joint
/// j are e_k × (j − c) (mixed by the orthonormalisation), so their norm relative to the
/// rotational rows is proportional to |j − c|.
int joint_nearest_centroid(const MatrixX& B) {
  const int nj = static_cast<int>(B.rows() / 6);
  int pin = 0;
  double best = -1.0;
  for (int j = 0; j < nj; ++j) {
    const double lever = B.block(6 * j, 3, 3, 3).squaredNorm() /
                         std::max(B.block(6 * j + 3, 3, 3, 3).squaredNorm(), std::numeric_limits<double>::min());
    if (best < 0.0 || lever < best) {
      best = lever;
      pin = j;
    }
  }
  return pin;
}

/// The lower triangle of K with the rows and columns of the pinned joint removed.
SparseMatrix reduced_lower(const SparseMatrix& K, const std::vector<int>& reduced_of, int nr) {
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(static_cast<std::size_t>(K.nonZeros() / 2 + K.rows()));
  for (int c = 0; c < K.outerSize(); ++c) {
    const int rc = reduced_of[static_cast<std::size_t>(c)];
    if (rc < 0) continue;
    for (SparseMatrix::InnerIterator it(K, c); it; ++it) {
      const int rr = reduced_of[static_cast<std::size_t>(it.row())];
      if (rr < 0 || rr < rc) continue;
      trip.emplace_back(rr, rc, it.value());
    }
  }
  SparseMatrix Krr(nr, nr);
  Krr.setFromTriplets(trip.begin(), trip.end());
  Krr.makeCompressed();
  return Krr;
}

void check_shapes(const SparseMatrix& K, const MatrixX& B, const ComplianceOptions& options) {
  if (auto why = options.validate(); !why.empty()) throw InputError(why);
  if (K.rows() != K.cols() || K.rows() % 6 != 0 || K.rows() < 12)
    throw InputError("stiffness: expected a square 6n x 6n matrix with n >= 2, got " + std::to_string(K.rows()) +
                     " x " + std::to_string(K.cols()));
  if (B.rows() != K.rows() || B.cols() != 6)
    throw InputError("rigid_modes: expected " + std::to_string(K.rows()) + " x 6, got " + std::to_string(B.rows()) +
                     " x " + std::to_string(B.cols()));
  const auto nj = K.rows() / 6;
  if (options.pin_joint >= nj)
    throw InputError("compliance.pin_joint: " + std::to_string(options.pin_joint) + " out of range [0, " +
                     std::to_string(nj - 1) + "]");
}
}  // namespace

CompliancePseudoInverse::CompliancePseudoInverse(const SparseMatrix& K, const MatrixX& rigid_modes,
                                                 const ComplianceOptions& options)
    : impl_(std::make_unique<Impl>()), B_(rigid_modes) {
  check_shapes(K, B_, options);
  n_ = static_cast<int>(K.rows());
  pin_ = options.pin_joint >= 0 ? options.pin_joint : joint_nearest_centroid(B_);
  reduced_of_.assign(static_cast<std::size_t>(n_), -1);
  global_of_.clear();
  global_of_.reserve(static_cast<std::size_t>(n_ - 6));
  for (int d = 0; d < n_; ++d) {
    if (d / 6 == pin_) continue;
    reduced_of_[static_cast<std::size_t>(d)] = static_cast<int>(global_of_.size());
    global_of_.push_back(d);
  }
  impl_->Krr = reduced_lower(K, reduced_of_, n_ - 6);
  impl_->backend = options.backend;
  const FactorOutcome f =
      options.backend == SparseBackend::kCholmod ? impl_->factor_cholmod() : impl_->factor_ldlt();
  if (!f.failure.empty()) {
    status_ = SolveStatus::kFailure;
    message_ = f.failure;
    return;
  }
  rcond_ = f.rcond;
  factor_nnz_ = f.nnz;
  if (f.not_pd || !(rcond_ >= options.mechanism_rcond)) {
    std::ostringstream os;
    os << "structure: the frame is a mechanism: the stiffness matrix with the 6 rigid-body DOFs of joint " << pin_
       << " pinned is not positive definite";
    if (f.not_pd) {
      if (f.bad_col >= 0)
        os << " (zero or negative pivot near DOF " << global_of_[static_cast<std::size_t>(f.bad_col)] << ", joint "
           << global_of_[static_cast<std::size_t>(f.bad_col)] / 6 << ")";
    } else {
      os << " (reciprocal condition " << rcond_ << " < " << options.mechanism_rcond << ")";
    }
    os << "; rank(K) < 6 n_jt - 6";
    message_ = os.str();
    status_ = SolveStatus::kInfeasible;
    return;
  }
  status_ = SolveStatus::kOptimal;
}

bool CompliancePseudoInverse::supernodal() const noexcept {
  return impl_ && impl_->backend == SparseBackend::kCholmod && impl_->L != nullptr && impl_->L->is_super != 0;
}

CompliancePseudoInverse::~CompliancePseudoInverse() = default;
CompliancePseudoInverse::CompliancePseudoInverse(CompliancePseudoInverse&&) noexcept = default;
CompliancePseudoInverse& CompliancePseudoInverse::operator=(CompliancePseudoInverse&&) noexcept = default;

MatrixX CompliancePseudoInverse::project(const MatrixX& P) const {
  if (P.rows() != n_)
    throw InputError("load: expected " + std::to_string(n_) + " rows, got " + std::to_string(P.rows()));
  return P - B_ * (B_.transpose() * P);
}

MatrixX CompliancePseudoInverse::apply(const MatrixX& P) const {
  if (!ok()) throw std::logic_error("CompliancePseudoInverse::apply: " + message_);
  const MatrixX Pt = project(P);  // step 1
  const int nr = n_ - 6;
  const auto k = static_cast<int>(P.cols());
  MatrixX br(nr, k);
  for (int r = 0; r < nr; ++r) br.row(r) = Pt.row(global_of_[static_cast<std::size_t>(r)]);
  MatrixX ur(nr, k);
  if (impl_->backend == SparseBackend::kCholmod) {  // step 2
    cholmod_dense b = dense_view(br, nr, k);
    auto& common = impl_->common;  // not thread-safe: one solver per thread
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl_->L, &b, &common);
    if (x == nullptr) throw SolverError("structure: CHOLMOD solve failed (status " + std::to_string(common.status) + ")");
    std::memcpy(ur.data(), x->x, sizeof(double) * static_cast<std::size_t>(nr) * static_cast<std::size_t>(k));
    cholmod_free_dense(&x, &common);
  } else {
    ur = impl_->ldlt.solve(br);
  }
  MatrixX u = MatrixX::Zero(n_, k);
  for (int r = 0; r < nr; ++r) u.row(global_of_[static_cast<std::size_t>(r)]) = ur.row(r);
  return u - B_ * (B_.transpose() * u);  // step 3
}

namespace {

/// OpenBLAS's own thread count, found at run time (no link-time dependency on OpenBLAS): while
/// dodeca runs its own solver threads, BLAS must not start more on the same cores.
class BlasThreadsGuard {
 public:
  explicit BlasThreadsGuard(int threads) {
    set_ = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    auto get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    if (set_ != nullptr && get != nullptr && threads > 1) {
      old_ = get();
      set_(1);
    }
  }
  ~BlasThreadsGuard() {
    if (old_ > 0) set_(old_);
  }
  BlasThreadsGuard(const BlasThreadsGuard&) = delete;
  BlasThreadsGuard& operator=(const BlasThreadsGuard&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int old_ = 0;
};

/// Runs `worker` on `threads` threads with BLAS single-threaded meanwhile, polling `progress`.
void run_norms_workers(const std::function<void(int)>& worker, int threads, int total,
                       const std::atomic<std::uint64_t>& done,
                       const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  BlasThreadsGuard guard(threads);
  std::function<void()> poll;
  if (progress) poll = [&] { progress(done.load(), static_cast<std::uint64_t>(total)); };
  run_workers(threads, worker, poll);
}

/// What both routes of translation_norms2 read: the loads, the index maps of the pinned
/// factorisation and the rigid modes of step 3. Rigid modes on the reduced DOFs and on the pinned
/// joint's translations: v = u − B Bᵀu with u = 0 on the pinned joint (step 3), so
/// ‖M^tr v‖² = Σ_tr,r (x − B_r c)² + ‖B_pin,tr c‖², c = B_rᵀ x.
struct NormsRequest {
  const SparseMatrix& loads;
  const std::vector<int>& ids;
  const std::vector<int>& reduced_of;  ///< global DOF -> reduced index, -1 if pinned
  const std::vector<int>& global_of;   ///< reduced index -> global DOF
  MatrixX Br;                          ///< B_r: the rigid modes on the reduced DOFs (nr × 6)
  MatrixX Bpin;                        ///< B_pin,tr: on the pinned joint's translations (3 × 6)
  int nr;                              ///< reduced DOFs
  int block;                           ///< right-hand sides solved at a time
  int nblocks;
  int threads;                         ///< at most nblocks
  const std::function<void(std::uint64_t, std::uint64_t)>& progress;
  const CancelToken& cancel;
};

/// The route of a supernodal factor (every frame big enough to matter): the sparse-right-hand-
/// side solver. The members are taken in the order of their first permuted row, so a block's
/// loads lie in neighbouring subtrees and share most of their forward paths.
VectorX supernodal_norms2(const NormsRequest& req, const cholmod_factor& L) {
  const int nr = req.nr;
  const auto m = static_cast<int>(req.ids.size());
  VectorX out = VectorX::Constant(m, -1.0);  // −1: not solved (cancelled)
  const detail::SupernodalSolver sn(L);
  std::vector<int> first(static_cast<std::size_t>(m), nr), order(static_cast<std::size_t>(m));
  for (int q = 0; q < m; ++q)
    for (SparseMatrix::InnerIterator it(req.loads, req.ids[static_cast<std::size_t>(q)]); it; ++it) {
      const int r = req.reduced_of[static_cast<std::size_t>(it.row())];
      if (r >= 0) first[static_cast<std::size_t>(q)] = std::min(first[static_cast<std::size_t>(q)], sn.permuted_row(r));
    }
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return first[static_cast<std::size_t>(a)] < first[static_cast<std::size_t>(b)];
  });
  // The rigid-mode correction in permuted rows: c = Brᵀ x, v = x − Br c on the reduced DOFs.
  MatrixX Brp(nr, 6);
  std::vector<int> trp;  // permuted rows of translational DOFs
  for (int p = 0; p < nr; ++p) {
    const int r = sn.original_row(p);
    Brp.row(p) = req.Br.row(r);
    if (req.global_of[static_cast<std::size_t>(r)] % 6 < 3) trp.push_back(p);
  }
  std::atomic<int> next{0};
  std::atomic<std::uint64_t> done{0};
  const std::function<void(int)> worker = [&](int) {
    detail::SupernodalSolver::Workspace w;
    MatrixX C, BpinC;
    VectorX s2, resid;
    for (int b = next++; b < req.nblocks && !req.cancel.requested(); b = next++) {
      const int q0 = b * req.block, k = std::min(req.block, m - q0);
      sn.begin(w, k);
      for (int q = 0; q < k; ++q)
        for (SparseMatrix::InnerIterator it(req.loads,
                                            req.ids[static_cast<std::size_t>(order[static_cast<std::size_t>(q0 + q)])]);
             it; ++it) {
          const int r = req.reduced_of[static_cast<std::size_t>(it.row())];
          if (r >= 0 && it.value() != 0.0) sn.set(w, q, sn.permuted_row(r), it.value());
        }
      sn.solve(w);
      const Eigen::Map<const MatrixX> X(w.y.data(), k, nr);  // row q = solution q, permuted
      C.noalias() = X * Brp;                                  // k × 6
      BpinC.noalias() = C * req.Bpin.transpose();             // k × 3
      s2 = BpinC.rowwise().squaredNorm();
      for (int p : trp) {
        resid.noalias() = X.col(p) - C * Brp.row(p).transpose();
        s2 += resid.cwiseAbs2();
      }
      for (int q = 0; q < k; ++q) out(order[static_cast<std::size_t>(q0 + q)]) = s2(q);
      done += static_cast<std::uint64_t>(k);
    }
  };
  run_norms_workers(worker, req.threads, m, done, req.progress);
  return out;
}

/// The route of a simplicial factor: dense blocks of right-hand sides, solved by cholmod_solve2
/// with CHOLMOD's factor `L`, or by Eigen's LDLᵀ `ldlt` when `L` is null (one thread: Eigen's
/// solve is not documented as thread-safe).
VectorX factor_norms2(const NormsRequest& req, cholmod_factor* L,
                      const Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower>& ldlt) {
  const int nr = req.nr, block = req.block;
  const auto m = static_cast<int>(req.ids.size());
  VectorX out = VectorX::Constant(m, -1.0);  // −1: not solved (cancelled)
  const bool chol = L != nullptr;
  std::atomic<int> next{0};
  std::atomic<std::uint64_t> done{0};
  std::atomic<bool> failed{false};
  std::string failure;
  std::mutex mu;  // guards `failure`
  std::vector<int> tr;  // reduced indices of translational DOFs
  for (int r = 0; r < nr; ++r)
    if (req.global_of[static_cast<std::size_t>(r)] % 6 < 3) tr.push_back(r);
  const std::function<void(int)> worker = [&](int) {
    cholmod_common common{};
    if (chol) {
      cholmod_start(&common);
      common.print = 0;
      common.error_handler = nullptr;
    }
    MatrixX rhs(nr, block), x(nr, block), c(6, block);
    cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;
    for (int b = next++; b < req.nblocks && !failed && !req.cancel.requested(); b = next++) {
      const int q0 = b * block, k = std::min(block, m - q0);
      rhs.leftCols(k).setZero();
      for (int q = 0; q < k; ++q)
        for (SparseMatrix::InnerIterator it(req.loads, req.ids[static_cast<std::size_t>(q0 + q)]); it; ++it) {
          const int r = req.reduced_of[static_cast<std::size_t>(it.row())];
          if (r >= 0) rhs(r, q) = it.value();
        }
      if (chol) {
        cholmod_dense bd = dense_view(rhs, nr, k);
        if (!cholmod_solve2(CHOLMOD_A, L, &bd, nullptr, &X, nullptr, &Y, &E, &common)) {
          std::lock_guard<std::mutex> lock(mu);
          failure = "structure: CHOLMOD solve failed (status " + std::to_string(common.status) + ")";
          failed = true;
          break;
        }
        x.leftCols(k) = Eigen::Map<const MatrixX>(static_cast<const double*>(X->x), nr, k);
      } else {
        x.leftCols(k) = ldlt.solve(rhs.leftCols(k));
      }
      c.leftCols(k).noalias() = req.Br.transpose() * x.leftCols(k);
      x.leftCols(k).noalias() -= req.Br * c.leftCols(k);
      for (int q = 0; q < k; ++q) {
        double s2 = (req.Bpin * c.col(q)).squaredNorm();
        for (int r : tr) s2 += x(r, q) * x(r, q);
        out(q0 + q) = s2;
      }
      done += static_cast<std::uint64_t>(k);
    }
    if (chol) {
      cholmod_free_dense(&X, &common);
      cholmod_free_dense(&Y, &common);
      cholmod_free_dense(&E, &common);
      cholmod_finish(&common);
    }
  };
  run_norms_workers(worker, chol ? req.threads : 1, m, done, req.progress);
  if (failed) throw SolverError(failure);
  return out;
}

}  // namespace

VectorX CompliancePseudoInverse::translation_norms2(const SparseMatrix& loads, const std::vector<int>& ids, int block,
                                                    int threads,
                                                    const std::function<void(std::uint64_t, std::uint64_t)>& progress,
                                                    const CancelToken& cancel) const {
  if (!ok()) throw std::logic_error("CompliancePseudoInverse::translation_norms2: " + message_);
  if (loads.rows() != n_)
    throw InputError("loads: expected " + std::to_string(n_) + " rows, got " + std::to_string(loads.rows()));
  if (block < 1) throw InputError("block: must be >= 1, got " + std::to_string(block));
  const int nr = n_ - 6;
  const auto m = static_cast<int>(ids.size());
  if (m == 0) return VectorX(0);
  const int nblocks = (m + block - 1) / block;
  NormsRequest req{.loads = loads,
                   .ids = ids,
                   .reduced_of = reduced_of_,
                   .global_of = global_of_,
                   .Br = MatrixX(nr, 6),
                   .Bpin = B_.middleRows(6 * pin_, 3),
                   .nr = nr,
                   .block = block,
                   .nblocks = nblocks,
                   .threads = std::max(1, std::min(threads, nblocks)),
                   .progress = progress,
                   .cancel = cancel};
  for (int r = 0; r < nr; ++r) req.Br.row(r) = B_.row(global_of_[static_cast<std::size_t>(r)]);
  if (supernodal()) return supernodal_norms2(req, *impl_->L);
  return factor_norms2(req, impl_->backend == SparseBackend::kCholmod ? impl_->L : nullptr, impl_->ldlt);
}

}  // namespace dodeca::structure
