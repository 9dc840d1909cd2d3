#include "dodeca/structure/indicators.hpp"

#include <Eigen/QR>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <sstream>
#include <thread>

#include "dodeca/config/configuration.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::structure {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A symmetric linear operator for Spectra given by a function y = op(x).
class FunctionOp {
 public:
  using Scalar = double;
  FunctionOp(Eigen::Index n, std::function<VectorX(const VectorX&)> f) : n_(n), f_(std::move(f)) {}
  [[nodiscard]] Eigen::Index rows() const { return n_; }
  [[nodiscard]] Eigen::Index cols() const { return n_; }
  void perform_op(const double* x_in, double* y_out) const {
    const VectorX x = Eigen::Map<const VectorX>(x_in, n_);
    Eigen::Map<VectorX>(y_out, n_) = f_(x);
    ++count_;
  }
  [[nodiscard]] int count() const { return count_; }

 private:
  Eigen::Index n_;
  std::function<VectorX(const VectorX&)> f_;
  mutable int count_ = 0;
};

struct TopEigen {
  bool ok = false;
  double value = 0.0;
  VectorX vector;
  int ops = 0;
  std::string why;
};

/// Largest eigenvalue of a symmetric PSD operator by Lanczos (Spectra, implicitly restarted).
TopEigen largest_eigen(Eigen::Index n, const std::function<VectorX(const VectorX&)>& f, const StructureOptions& o) {
  FunctionOp op(n, f);
  TopEigen r;
  const int nev = n > 2 ? 2 : 1;
  const int ncv = static_cast<int>(std::min<Eigen::Index>(std::max(o.lanczos_ncv, 2 * nev + 1), n));
  if (ncv <= nev) {  // tiny operator: dense
    MatrixX M(n, n);
    for (Eigen::Index c = 0; c < n; ++c) M.col(c) = f(VectorX::Unit(n, c));
    Eigen::SelfAdjointEigenSolver<MatrixX> es(0.5 * (M + M.transpose()));
    r.ok = true;
    r.value = es.eigenvalues()(n - 1);
    r.vector = es.eigenvectors().col(n - 1);
    r.ops = static_cast<int>(n);
    return r;
  }
  Spectra::SymEigsSolver<FunctionOp> eigs(op, nev, ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, o.lanczos_max_iterations, o.lanczos_tolerance,
               Spectra::SortRule::LargestAlge);
  r.ops = op.count();
  if (eigs.info() != Spectra::CompInfo::Successful) {
    r.why = "Lanczos (Spectra SymEigsSolver) did not converge in " + std::to_string(o.lanczos_max_iterations) +
            " restarts";
    return r;
  }
  r.ok = true;
  r.value = eigs.eigenvalues()(0);
  r.vector = eigs.eigenvectors().col(0);
  return r;
}

/// Wilson–Hilferty lower quantile of χ²_k / k at `z` standard deviations (clamped at 0).
double chi2_lower_quantile(int k, double z) {
  const double v = 2.0 / (9.0 * k);
  const double base = 1.0 - v - z * std::sqrt(v);
  return base > 0.0 ? base * base * base : 0.0;
}

}  // namespace

std::string StructureOptions::validate() const {
  if (auto w = frame.validate(); !w.empty()) return w;
  if (auto w = compliance.validate(); !w.empty()) return w;
  std::ostringstream os;
  if (lanczos_ncv < 3) os << "structure.lanczos_ncv: must be >= 3, got " << lanczos_ncv;
  else if (lanczos_max_iterations < 1) os << "structure.lanczos_max_iterations: must be >= 1, got " << lanczos_max_iterations;
  else if (!(lanczos_tolerance > 0.0 && lanczos_tolerance < 1e-2)) os << "structure.lanczos_tolerance: must be in (0, 0.01), got " << lanczos_tolerance;
  else if (sigma2_exact_limit < 0) os << "structure.sigma2_exact_limit: must be >= 0, got " << sigma2_exact_limit;
  else if (sigma2_probes < 8) os << "structure.sigma2_probes: must be >= 8, got " << sigma2_probes;
  else if (!(sigma2_screen_sigmas >= 0.0 && std::isfinite(sigma2_screen_sigmas))) os << "structure.sigma2_screen_sigmas: must be finite and >= 0, got " << sigma2_screen_sigmas;
  else if (sigma2_max_screened_solves < 1) os << "structure.sigma2_max_screened_solves: must be >= 1, got " << sigma2_max_screened_solves;
  else if (solve_block < 1) os << "structure.solve_block: must be >= 1, got " << solve_block;
  else if (threads < 0) os << "structure.threads: must be >= 0 (0 = all cores), got " << threads;
  return os.str();
}

FrameAnalysis::FrameAnalysis(Frame frame, const BeamSection& section, const ComplianceOptions& options)
    : frame_(std::move(frame)), section_(section) {
  if (auto why = section_.validate(); !why.empty()) throw InputError(why);
  // Coincidence tolerance in the frame's own units: tol::kGeometry relative to the frame size.
  validate_frame(frame_, tol::kGeometry);
  K_ = assemble_stiffness(frame_, section_);
  A_ = assemble_axial_rows(frame_, section_);
  B_ = rigid_body_modes(frame_);
  // Unbalanced force directions: the force parts of the rigid modes (eq. 22 with m = 0).
  const int n = frame_.num_joints();
  Vector3 c = Vector3::Zero();
  for (int j = 0; j < n; ++j) c += joint_m(frame_, j);
  c /= n;
  MatrixX C = MatrixX::Zero(3 * n, 6);
  for (int j = 0; j < n; ++j) {
    const Vector3 d = joint_m(frame_, j) - c;
    for (int k = 0; k < 3; ++k) {
      C(3 * j + k, k) = 1.0;
      C.block<3, 1>(3 * j, 3 + k) = Vector3::Unit(k).cross(d);
    }
  }
  Eigen::ColPivHouseholderQR<MatrixX> qr(C);
  const auto rank = qr.rank();
  C_ = (qr.householderQ() * MatrixX::Identity(3 * n, 6)).leftCols(rank);
  solver_ = std::make_unique<CompliancePseudoInverse>(K_, B_, options);
}

MatrixX FrameAnalysis::forces_to_load(const MatrixX& f) const {
  const int n = num_joints();
  if (f.rows() != 3 * n) throw InputError("forces: expected " + std::to_string(3 * n) + " rows, got " + std::to_string(f.rows()));
  MatrixX P = MatrixX::Zero(6 * n, f.cols());
  for (int j = 0; j < n; ++j) P.middleRows(6 * j, 3) = f.middleRows(3 * j, 3);
  return P;
}

MatrixX FrameAnalysis::moments_to_load(const MatrixX& m) const {
  const int n = num_joints();
  if (m.rows() != 3 * n) throw InputError("moments: expected " + std::to_string(3 * n) + " rows, got " + std::to_string(m.rows()));
  MatrixX P = MatrixX::Zero(6 * n, m.cols());
  for (int j = 0; j < n; ++j) P.middleRows(6 * j + 3, 3) = m.middleRows(3 * j, 3);
  return P;
}

MatrixX FrameAnalysis::translations(const MatrixX& v) const {
  const int n = num_joints();
  MatrixX s(3 * n, v.cols());
  for (int j = 0; j < n; ++j) s.middleRows(3 * j, 3) = v.middleRows(6 * j, 3);
  return s;
}

MatrixX FrameAnalysis::rotations(const MatrixX& v) const {
  const int n = num_joints();
  MatrixX r(3 * n, v.cols());
  for (int j = 0; j < n; ++j) r.middleRows(3 * j, 3) = v.middleRows(6 * j + 3, 3);
  return r;
}

MatrixX FrameAnalysis::balance_forces(const MatrixX& f) const { return f - C_ * (C_.transpose() * f); }

namespace {
/// What every indicator needs: the analysed frame, the options, and whether loads are restricted
/// to balanced force sets (then inputs and outputs are projected onto them).
struct IndicatorContext {
  const FrameAnalysis& fa;
  const StructureOptions& o;
  Eigen::Index n3;  ///< 3 n^jt, the size of a joint-force vector
  bool bal;

  [[nodiscard]] MatrixX in_f(const VectorX& x) const { return bal ? fa.balance_forces(x) : MatrixX(x); }
  [[nodiscard]] VectorX out_f(const MatrixX& y) const { return bal ? VectorX(fa.balance_forces(y)) : VectorX(y); }
};

/// σ1, eq. (28): λ_max of the PSD operator f ↦ M^tr K⁺ M^trᵀ f. False (with res.message) on failure.
bool sigma1_into(const IndicatorContext& c, StructureResult& res) {
  const auto t0 = Clock::now();
  auto s1 = largest_eigen(
      c.n3,
      [&](const VectorX& f) -> VectorX {
        return c.out_f(c.fa.translations(c.fa.displacements(c.fa.forces_to_load(c.in_f(f)))));
      },
      c.o);
  res.seconds_sigma1 = seconds_since(t0);
  res.lanczos_operations += s1.ops;
  if (!s1.ok) {
    res.status = SolveStatus::kFailure;
    res.message = "structure: sigma1: " + s1.why;
    return false;
  }
  res.sigma1 = s1.value;
  res.sigma1_forces = s1.vector.normalized();
  return true;
}

/// ‖row i of eq. (31)'s matrix‖² for the members `ids`: row i is (M^tr K⁺ a_i)ᵀ with
/// a_i = (M_i^ax K^mb)ᵀ = column i of At (K⁺ is symmetric), one solve per member.
void solve_members(const IndicatorContext& c, const SparseMatrix& At, const std::vector<int>& ids, int threads,
                   VectorX& row_norm2, StructureResult& res) {
  const StructureOptions& o = c.o;
  if (!c.bal) {
    // One right-hand side per member, blocked and threaded on the shared factorisation.
    const VectorX r2 = c.fa.solver().translation_norms2(At, ids, o.solve_block, threads, o.progress, o.cancel);
    for (std::size_t q = 0; q < ids.size(); ++q) row_norm2[ids[q]] = r2(static_cast<Eigen::Index>(q));
    res.sigma2_members_solved += static_cast<int>((r2.array() >= 0.0).count());
    return;
  }
  for (std::size_t b0 = 0; b0 < ids.size() && !o.cancel.requested(); b0 += static_cast<std::size_t>(o.solve_block)) {
    const std::size_t b1 = std::min(ids.size(), b0 + static_cast<std::size_t>(o.solve_block));
    MatrixX rhs = MatrixX::Zero(At.rows(), static_cast<Eigen::Index>(b1 - b0));
    for (std::size_t q = b0; q < b1; ++q)
      for (SparseMatrix::InnerIterator it(At, ids[q]); it; ++it) rhs(it.row(), static_cast<Eigen::Index>(q - b0)) = it.value();
    const MatrixX r = c.fa.balance_forces(c.fa.translations(c.fa.displacements(rhs)));
    for (std::size_t q = b0; q < b1; ++q) row_norm2[ids[q]] = r.col(static_cast<Eigen::Index>(q - b0)).squaredNorm();
    res.sigma2_members_solved += static_cast<int>(b1 - b0);
  }
}

/// Deviation from eq. (31) (only when asked for: sigma2_exact_limit below n^mb): eq. (31) is a max
/// over all members; here the maximum is searched with a randomised screening (exact values for the
/// solved candidates, a statistical certificate for the rest, see sigma2_certified).
/// Screening: for Gaussian z, (A K⁺ M^trᵀ z)_i = r_i · z, so ‖W_i‖²/k estimates ‖r_i‖² with
/// ‖r_i‖² χ²_k/k statistics. Members are then solved exactly in decreasing order of the estimate
/// until no remaining one can exceed the best exact value (at the chosen confidence).
void sigma2_screened(const IndicatorContext& c, const SparseMatrix& At, int threads, VectorX& row_norm2,
                     StructureResult& res) {
  const StructureOptions& o = c.o;
  const int nm = c.fa.num_members();
  std::mt19937_64 rng(o.sigma2_seed);
  std::normal_distribution<double> gauss;
  MatrixX Z(c.n3, o.sigma2_probes);
  for (Eigen::Index col = 0; col < Z.cols(); ++col)
    for (Eigen::Index r = 0; r < c.n3; ++r) Z(r, col) = gauss(rng);
  if (c.bal) Z = c.fa.balance_forces(Z);
  MatrixX W(nm, Z.cols());
  for (Eigen::Index c0 = 0; c0 < Z.cols(); c0 += o.solve_block) {
    const Eigen::Index nc = std::min<Eigen::Index>(o.solve_block, Z.cols() - c0);
    W.middleCols(c0, nc) = c.fa.axial_loads(c.fa.displacements(c.fa.forces_to_load(Z.middleCols(c0, nc))));
  }
  VectorX est = W.rowwise().squaredNorm() / static_cast<double>(o.sigma2_probes);
  std::vector<int> order(static_cast<std::size_t>(nm));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return est[a] > est[b]; });
  const double q = chi2_lower_quantile(o.sigma2_probes, o.sigma2_screen_sigmas);
  std::size_t next = 0;
  double best = 0.0;
  const auto cap = static_cast<std::size_t>(o.sigma2_max_screened_solves);
  while (next < order.size() && next < cap && est[order[next]] / q > best && !o.cancel.requested()) {
    const std::size_t end = std::min({order.size(), next + static_cast<std::size_t>(o.solve_block), cap});
    solve_members(c, At, std::vector<int>(order.begin() + static_cast<long>(next), order.begin() + static_cast<long>(end)),
                  threads, row_norm2, res);
    for (std::size_t k = next; k < end; ++k) best = std::max(best, row_norm2[order[k]]);
    next = end;
  }
  const double remaining = next < order.size() ? est[order[next]] / q : 0.0;
  res.sigma2_certified = remaining <= best;
  res.sigma2_upper_bound = std::sqrt(std::max(best, remaining));
  res.sigma2_method = "screened-exact";
}

/// σ2, eq. (31), and the worst load case. a_i is balanced (rigid motions load no member), so
/// K⁺ a_i is one solve.
void sigma2_into(const IndicatorContext& c, StructureResult& res) {
  const StructureOptions& o = c.o;
  const auto t0 = Clock::now();
  const SparseMatrix At = c.fa.axial_rows().transpose();  // 6n^jt × n^mb, column i = a_i
  const int nm = c.fa.num_members();
  VectorX row_norm2 = VectorX::Constant(nm, -1.0);
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (nm <= o.sigma2_exact_limit || chi2_lower_quantile(o.sigma2_probes, o.sigma2_screen_sigmas) <= 0.0) {
    std::vector<int> all(static_cast<std::size_t>(nm));
    std::iota(all.begin(), all.end(), 0);
    solve_members(c, At, all, threads, row_norm2, res);
    res.sigma2_method = "exact-all-members";
    res.sigma2_certified = res.sigma2_members_solved == nm;  // false when interrupted
  } else {
    sigma2_screened(c, At, threads, row_norm2, res);
  }
  Eigen::Index worst = 0;
  res.sigma2 = std::sqrt(std::max(0.0, row_norm2.maxCoeff(&worst)));  // 0 if interrupted before any solve
  res.worst_member = static_cast<int>(worst);
  if (res.sigma2_method == "exact-all-members" && res.sigma2_certified) res.sigma2_upper_bound = res.sigma2;
  MatrixX r = c.fa.translations(c.fa.displacements(MatrixX(At.col(worst))));
  if (c.bal) r = c.fa.balance_forces(r);
  // Worst load x = −r/‖r‖: the worst member's axial load is −σ2 (compression, buckling side).
  res.sigma2_forces = -r.col(0).normalized();
  res.seconds_sigma2 = seconds_since(t0);
}

/// The companion gains forces→rotations, moments→translations, moments→rotations. False (with
/// res.message) on failure.
bool companions_into(const IndicatorContext& c, StructureResult& res) {
  const FrameAnalysis& fa = c.fa;
  const auto t0 = Clock::now();
  // σ_max(M^rot K⁺ M^trᵀ)² = λ_max(M^tr K⁺ M^rotᵀ M^rot K⁺ M^trᵀ).
  auto fr = largest_eigen(
      c.n3,
      [&](const VectorX& f) -> VectorX {
        const MatrixX rot = fa.rotations(fa.displacements(fa.forces_to_load(c.in_f(f))));
        return c.out_f(fa.translations(fa.displacements(fa.moments_to_load(rot))));
      },
      c.o);
  auto mr = largest_eigen(
      c.n3, [&](const VectorX& m) -> VectorX { return fa.rotations(fa.displacements(fa.moments_to_load(m))); }, c.o);
  res.lanczos_operations += fr.ops + mr.ops;
  if (!fr.ok || !mr.ok) {
    res.status = SolveStatus::kFailure;
    res.message = "structure: companion indicators: " + (fr.ok ? mr.why : fr.why);
    return false;
  }
  res.forces_to_rotations = std::sqrt(std::max(fr.value, 0.0));
  res.moments_to_translations = res.forces_to_rotations;  // σ_max(Xᵀ) = σ_max(X), K⁺ = K⁺ᵀ
  res.moments_to_rotations = mr.value;
  res.seconds_companions = seconds_since(t0);
  return true;
}
}  // namespace

StructureResult analyze(const FrameAnalysis& fa, const StructureOptions& o) {
  if (auto why = o.validate(); !why.empty()) throw InputError(why);
  StructureResult res;
  res.joints = fa.num_joints();
  res.members = fa.num_members();
  res.length_unit_m = fa.frame().length_unit_m;
  res.factor_nonzeros = fa.solver().factor_nonzeros();
  res.rcond = fa.solver().rcond();
  res.pinned_joint = fa.solver().pinned_joint();
  if (!fa.ok()) {
    res.status = fa.solver().status();
    res.message = fa.message();
    return res;
  }
  const IndicatorContext ctx{fa, o, 3 * static_cast<Eigen::Index>(fa.num_joints()), o.balanced_forces_only};
  if (!sigma1_into(ctx, res)) return res;
  sigma2_into(ctx, res);
  if (o.cancel.requested()) {
    res.status = SolveStatus::kInterrupted;
    res.sigma2_certified = false;
    res.message = "structure: interrupted after " + std::to_string(res.sigma2_members_solved) + " of " +
                  std::to_string(res.members) +
                  " member solves: sigma2 is the largest over the members solved (a lower bound); companions skipped";
    return res;
  }
  if (o.companions && !companions_into(ctx, res)) return res;
  res.status = SolveStatus::kOptimal;
  return res;
}

std::unique_ptr<FrameAnalysis> make_frame_analysis(const Configuration& config, const StructureOptions& options) {
  if (auto why = options.validate(); !why.empty()) throw InputError(why);
  const BeamSection section = tube_section(config.params().tube);
  return std::make_unique<FrameAnalysis>(build_frame(config, options.frame), section, options.compliance);
}

StructureResult analyze_structure(const Configuration& config, const StructureOptions& options) {
  auto fa = make_frame_analysis(config, options);
  return analyze(*fa, options);
}

}  // namespace dodeca::structure
