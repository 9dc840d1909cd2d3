#include "dodeca/structure/modal.hpp"

#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/structure/load_cases.hpp"

namespace dodeca::structure {

namespace {

/// y = (K − σM)⁻¹ x by a sparse LDLᵀ (PD for σ < 0).
class ShiftInvertOp {
 public:
  using Scalar = double;
  ShiftInvertOp(const SparseMatrix& K, const SparseMatrix& M) : K_(K), M_(M) {}
  [[nodiscard]] Eigen::Index rows() const { return K_.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return K_.cols(); }
  void set_shift(const Scalar& sigma) {
    const SparseMatrix A = K_ - sigma * M_;
    ldlt_.compute(A);
  }
  void perform_op(const Scalar* x_in, Scalar* y_out) const {
    Eigen::Map<VectorX>(y_out, K_.rows()) = ldlt_.solve(Eigen::Map<const VectorX>(x_in, K_.rows()));
  }
  [[nodiscard]] bool ok() const { return ldlt_.info() == Eigen::Success; }

 private:
  const SparseMatrix& K_;
  const SparseMatrix& M_;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
};

}  // namespace

std::string ModalOptions::validate() const {
  std::ostringstream os;
  if (num_modes < 1) os << "modal.num_modes: must be >= 1, got " << num_modes;
  else if (!(rotor_rev_per_s_at_u1 > 0.0 && std::isfinite(rotor_rev_per_s_at_u1)))
    os << "modal.rotor_rev_per_s_at_u1: must be finite and > 0, got " << rotor_rev_per_s_at_u1;
  else if (!(rigid_fraction > 0.0 && rigid_fraction < 1.0)) os << "modal.rigid_fraction: must be in (0, 1), got " << rigid_fraction;
  return os.str();
}

ModalResult modal_analysis(const Configuration& config, const FrameAnalysis& fa, const ModalOptions& o) {
  if (auto why = o.validate(); !why.empty()) throw InputError(why);
  const Frame& frame = fa.frame();
  const BeamSection& s = fa.section();
  // Remaining module mass (module minus its members) lumped at the module's vertices.
  const double member_mass = s.density_kg_m3 * s.area_m2 * geometry::kEdgeLength * frame.length_unit_m * geometry::kNumEdges;
  const double lumped = std::max(0.0, config.params().mass_kg - member_mass);
  VectorX jm = VectorX::Zero(frame.num_joints());
  for (const auto& mj : frame.module_joints)
    for (int j : mj) jm(j) += lumped / geometry::kNumVertices;
  ModalResult res = modal_analysis_frame(fa, jm, o);
  if (res.status != SolveStatus::kOptimal) return res;
  const LoadCaseResult h = evaluate_load_case(config, fa, LoadCase::kHover);
  const double u_mean = std::max(0.0, h.control_input.mean());
  res.hover_rotor_hz = o.rotor_rev_per_s_at_u1 * std::sqrt(u_mean);  // u ∝ squared rotor speed
  return res;
}

ModalResult modal_analysis_frame(const FrameAnalysis& fa, const VectorX& jm, const ModalOptions& o) {
  if (auto why = o.validate(); !why.empty()) throw InputError(why);
  const Frame& frame = fa.frame();
  const BeamSection& s = fa.section();
  ModalResult res;
  const SparseMatrix M = assemble_mass(frame, s, jm);
  const SparseMatrix& K = fa.stiffness();
  VectorX ux = VectorX::Zero(K.rows());
  for (int j = 0; j < frame.num_joints(); ++j) ux(6 * j) = 1.0;
  res.total_mass_kg = ux.dot(M * ux);
  // Shift: below zero, scaled to the problem (mean diagonal ratio), so that K − σM is PD.
  const double scale = K.diagonal().mean() / M.diagonal().mean();
  const double sigma = -o.shift_fraction * scale;
  ShiftInvertOp op(K, M);
  Spectra::SparseSymMatProd<double> bop(M);
  const int nev = std::min<int>(6 + o.num_modes, static_cast<int>(K.rows()) - 1);
  const int ncv = std::min<int>(std::max(2 * nev + 1, 20), static_cast<int>(K.rows()));
  Spectra::SymGEigsShiftSolver<ShiftInvertOp, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert> eigs(
      op, bop, nev, ncv, sigma);
  if (!op.ok()) {
    res.status = SolveStatus::kFailure;
    res.message = "modal: K - sigma M is not positive definite";
    return res;
  }
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, o.lanczos_tolerance, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful) {
    res.status = SolveStatus::kFailure;
    res.message = "modal: shift-invert Lanczos did not converge";
    return res;
  }
  const VectorX lam = eigs.eigenvalues();  // ascending (SmallestAlge sorting)
  const MatrixX vec = eigs.eigenvectors();
  const double ref = lam.cwiseAbs().maxCoeff();
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < lam.size(); ++i)
    if (lam[i] > o.rigid_fraction * ref) keep.push_back(static_cast<int>(i));
  const int nk = std::min<int>(o.num_modes, static_cast<int>(keep.size()));
  res.frequencies_hz.resize(nk);
  res.modes.resize(K.rows(), nk);
  for (int k = 0; k < nk; ++k) {
    res.frequencies_hz[k] = std::sqrt(lam[keep[static_cast<std::size_t>(k)]]) / (2 * std::numbers::pi);
    res.modes.col(k) = vec.col(keep[static_cast<std::size_t>(k)]);
  }
  res.status = SolveStatus::kOptimal;
  return res;
}

}  // namespace dodeca::structure
