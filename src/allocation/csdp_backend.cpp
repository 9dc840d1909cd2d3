// CSDP back-end of Program III.3 in second-order-cone form: each cone ‖L d_jᵀ‖ ≤ margin_j s is the
// arrow LMI [[margin_j s I_q, x_j], [x_jᵀ, margin_j s]] ⪰ 0 with x_j = L d_jᵀ, and the equalities
// P D = I are eliminated by D = D0 + N Z (N an orthonormal null-space basis of P).
extern "C" {
#include <csdp/declarations.h>
}

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "csdp_backend.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::allocation::detail {
namespace {

template <class T>
T* csdp_alloc(std::size_t count) {
  void* p = std::calloc(count, sizeof(T));
  if (p == nullptr) throw SolverError("csdp: out of memory");
  return static_cast<T*>(p);
}

/// Appends a sparse block (block `blk`, size `size`) with the given upper-triangular entries.
sparseblock* make_block(int constraint, int blk, int size, const std::vector<int>& ii, const std::vector<int>& jj,
                        const std::vector<double>& vv) {
  auto* b = csdp_alloc<sparseblock>(1);
  b->next = nullptr;
  b->nextbyblock = nullptr;
  b->numentries = static_cast<int>(vv.size());
  b->entries = csdp_alloc<double>(vv.size() + 1);
  b->iindices = csdp_alloc<int>(vv.size() + 1);
  b->jindices = csdp_alloc<int>(vv.size() + 1);
  for (std::size_t e = 0; e < vv.size(); ++e) {
    b->entries[e + 1] = vv[e];
    b->iindices[e + 1] = ii[e];
    b->jindices[e + 1] = jj[e];
  }
  b->blocknum = blk;
  b->blocksize = size;
  b->constraintnum = constraint;
  b->issparse = 1;
  return b;
}

/// CSDP prints its iterations on stdout; the library never prints, so stdout is sent to /dev/null
/// for the duration of the call (serialised: the redirection is process-wide).
// Deviation: easy_sdp offers no quiet mode; redirecting the file descriptor is the only way to keep
// the CLI's --json output clean without re-implementing easy_sdp's workspace set-up.
class StdoutSilencer {
 public:
  StdoutSilencer() {
    std::fflush(stdout);
    saved_ = dup(STDOUT_FILENO);
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) {
      dup2(devnull, STDOUT_FILENO);
      close(devnull);
    }
  }
  ~StdoutSilencer() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      dup2(saved_, STDOUT_FILENO);
      close(saved_);
    }
  }
  StdoutSilencer(const StdoutSilencer&) = delete;
  StdoutSilencer& operator=(const StdoutSilencer&) = delete;

 private:
  int saved_ = -1;
};

std::mutex& csdp_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

namespace {

/// L (q × r) with Lᵀ L = W from the eigen-decomposition of W, rank by tol::kRankRelative; the
/// kept eigenvectors Vq and eigenvalues lam (L = diag(√lam) Vqᵀ).
struct WeightFactor {
  Eigen::MatrixXd L, Vq;
  Eigen::VectorXd lam;
};
WeightFactor factor_weight(const Eigen::MatrixXd& W) {
  const int r = static_cast<int>(W.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(W);
  const double emax = es.eigenvalues().cwiseAbs().maxCoeff();
  std::vector<int> keep;
  for (int i = 0; i < r; ++i)
    if (es.eigenvalues()(i) > tol::kRankRelative * emax) keep.push_back(i);
  const int q = static_cast<int>(keep.size());
  WeightFactor f;
  f.Vq.resize(r, q);
  f.lam.resize(q);
  for (int c = 0; c < q; ++c) {
    f.Vq.col(c) = es.eigenvectors().col(keep[static_cast<std::size_t>(c)]);
    f.lam(c) = es.eigenvalues()(keep[static_cast<std::size_t>(c)]);
  }
  f.L = f.lam.cwiseSqrt().asDiagonal() * f.Vq.transpose();
  return f;
}

/// Orthonormal basis (n × (n − r)) of the null space of P (r × n, full row rank), by QR of Pᵀ.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& P) {
  const int r = static_cast<int>(P.rows()), n = static_cast<int>(P.cols());
  Eigen::MatrixXd N(n, n - r);
  if (n > r) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(P.transpose());
    const Eigen::MatrixXd Qfull = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
    N = Qfull.rightCols(n - r);
  }
  return N;
}

/// The arrow-LMI problem in CSDP's data structures: n blocks of size q + 1, the k = nz q + 1 dual
/// variables y (the null-space coefficients, then s̃, minimised).
struct CsdpProblem {
  blockmatrix C{};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  int n = 0, k = 0, bs = 0;
};
CsdpProblem build_problem(const Eigen::MatrixXd& X0, const Eigen::MatrixXd& N, const Eigen::VectorXd& margin, int q) {
  CsdpProblem pr;
  const int n = static_cast<int>(X0.rows()), nz = static_cast<int>(N.cols());
  pr.n = n;
  pr.k = nz * q + 1;
  pr.bs = q + 1;
  const int k = pr.k, bs = pr.bs;
  pr.C.nblocks = n;
  pr.C.blocks = csdp_alloc<blockrec>(static_cast<std::size_t>(n) + 1);
  for (int j = 0; j < n; ++j) {
    blockrec& b = pr.C.blocks[j + 1];
    b.blockcategory = MATRIX;
    b.blocksize = bs;
    b.data.mat = csdp_alloc<double>(static_cast<std::size_t>(bs * bs));
    for (int c = 0; c < q; ++c) {
      b.data.mat[ijtok(c + 1, bs, bs)] = -X0(j, c);
      b.data.mat[ijtok(bs, c + 1, bs)] = -X0(j, c);
    }
  }
  pr.a = csdp_alloc<double>(static_cast<std::size_t>(k) + 1);
  pr.a[k] = 1.0;  // minimise s̃
  pr.constraints = csdp_alloc<constraintmatrix>(static_cast<std::size_t>(k) + 1);
  for (int kk = 0; kk < nz; ++kk) {
    for (int c = 0; c < q; ++c) {
      const int ci = kk * q + c + 1;
      sparseblock* tail = nullptr;
      for (int j = 0; j < n; ++j) {
        if (N(j, kk) == 0.0) continue;
        sparseblock* blk = make_block(ci, j + 1, bs, {c + 1}, {bs}, {N(j, kk)});
        if (tail == nullptr) pr.constraints[ci].blocks = blk; else tail->next = blk;
        tail = blk;
      }
    }
  }
  sparseblock* tail = nullptr;
  for (int j = 0; j < n; ++j) {
    std::vector<int> ii, jj;
    std::vector<double> vv;
    for (int c = 1; c <= bs; ++c) {
      ii.push_back(c);
      jj.push_back(c);
      vv.push_back(margin(j));
    }
    sparseblock* blk = make_block(k, j + 1, bs, ii, jj, vv);
    if (tail == nullptr) pr.constraints[k].blocks = blk; else tail->next = blk;
    tail = blk;
  }
  return pr;
}

/// Status and message of easy_sdp's return code.
void set_status(int ret, RowSolution& out) {
  static const char* const kText[] = {"success",         "primal infeasible",       "dual infeasible",
                                      "partial success", "maximum iterations",      "stuck at edge of primal",
                                      "stuck at edge of dual", "lack of progress", "X, Z or O singular",
                                      "NaN or Inf detected"};
  out.solver_status = (ret >= 0 && ret <= 9) ? kText[ret] : "unknown return code " + std::to_string(ret);
  switch (ret) {
    case 0: out.status = SolveStatus::kOptimal; break;
    case 3: out.status = SolveStatus::kFeasible; out.message = "CSDP: partial success (full accuracy not reached)"; break;
    case 1:
    case 2: out.status = SolveStatus::kInfeasible; out.message = "CSDP: " + out.solver_status; break;
    case 4: out.status = SolveStatus::kLimit; out.message = "CSDP: maximum iterations"; break;
    default: out.status = SolveStatus::kFailure; out.message = "CSDP failed: " + out.solver_status;
  }
}

}  // namespace

RowSolution solve_csdp_socp(const Eigen::MatrixXd& P, const Eigen::MatrixXd& W, const Eigen::VectorXd& margin,
                            const ProgramOptions& options) {
  (void)options;  // easy_sdp reads its tolerances from param.csdp (defaults 1e-8)
  const auto t0 = std::chrono::steady_clock::now();
  const WeightFactor f = factor_weight(W);
  const int q = static_cast<int>(f.lam.size());
  const Eigen::MatrixXd D0 = min_norm_solution(P);
  const Eigen::MatrixXd N = null_space(P);
  const int nz = static_cast<int>(N.cols());
  CsdpProblem pr = build_problem(D0 * f.L.transpose(), N, margin, q);  // row j of X0: (L D0_jᵀ)ᵀ
  const int n = pr.n, k = pr.k, bs = pr.bs;
  blockmatrix X, Z;
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  int ret = 0;
  {
    std::lock_guard<std::mutex> lock(csdp_mutex());
    StdoutSilencer quiet;
    initsoln(n * bs, k, pr.C, pr.a, pr.constraints, &X, &y, &Z);
    ret = easy_sdp(n * bs, k, pr.C, pr.a, pr.constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
  }
  RowSolution out;
  const Eigen::VectorXd yv = Eigen::Map<Eigen::VectorXd>(y + 1, k);
  Eigen::MatrixXd Y(nz, q);
  for (int kk = 0; kk < nz; ++kk)
    for (int c = 0; c < q; ++c) Y(kk, c) = yv(kk * q + c);
  out.tau = yv(k - 1);
  out.D = D0;
  if (nz > 0) out.D += N * (Y * f.lam.cwiseSqrt().cwiseInverse().asDiagonal() * f.Vq.transpose());
  out.dual_infeasibility = std::abs(dobj - pobj) / (1.0 + std::abs(dobj) + std::abs(pobj));
  free_prob(n * bs, k, pr.C, pr.a, pr.constraints, X, y, Z);
  set_status(ret, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace dodeca::allocation::detail
