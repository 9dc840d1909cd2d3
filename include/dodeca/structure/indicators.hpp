#pragma once
/// @file Structural performance indicators (Section IV.B): the maximum compliance σ1 (eq. 28),
/// the maximum member axial load σ2 (eq. 31), and the companion indicators mentioned after
/// eq. (28), all computed on the sparse factorisation (compliance_solver.hpp) without forming
/// K⁺ or M^tr K⁺ M^trᵀ.
///
/// Units: with the frame in metres, σ1 is in m/N and σ2 is dimensionless (N per N). K⁺ is the
/// Moore–Penrose pseudo-inverse of K in the SI DOF metric (metres and radians): the projection of
/// an unbalanced load on range(K) and the rigid-motion-free displacement (eq. 21) both depend on
/// that metric, so σ1 and σ2 depend on the length unit (see docs/structure.md).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dodeca/cancel.hpp"
#include "dodeca/status.hpp"
#include "dodeca/structure/compliance_solver.hpp"

namespace dodeca {
class Configuration;
}

namespace dodeca::structure {

/// Options of the indicator computations. Defaults reproduce the paper's definitions.
struct StructureOptions {
  FrameOptions frame;
  ComplianceOptions compliance;
  /// Lanczos (Spectra SymEigsSolver): Krylov dimension (clipped to the problem size), iteration
  /// limit and relative tolerance of the Ritz values.
  int lanczos_ncv = 24;
  int lanczos_max_iterations = 2000;
  double lanczos_tolerance = 1e-11;
  /// Also compute the companion indicators (forces→rotations, moments→translations, moments→rotations).
  bool companions = true;
  /// Deviation switch (off = the paper): maximise σ1, σ2 over balanced force vectors only
  /// (Σf = 0, Σ j × f = 0) instead of all unit force vectors. Used to study Table I.
  bool balanced_forces_only = false;
  /// σ2 is computed exactly over all members when n^mb ≤ this (the default: always, one
  /// right-hand side per member in multi-RHS supernodal solves on `threads` threads); above it, a
  /// randomised screening (`sigma2_probes` Gaussian probes) selects the candidate members, which
  /// are then computed exactly.
  int sigma2_exact_limit = 100'000'000;
  int sigma2_probes = 64;
  /// Screening confidence: a member is skipped only if its estimated row norm² is below the best
  /// exact one times the Wilson–Hilferty lower quantile of χ²_k/k at this many standard deviations.
  double sigma2_screen_sigmas = 6.0;
  /// Cap on the exact member solves after screening (each costs one solve). When the cap is hit
  /// before the bound certifies the maximum, σ2 is the exact maximum over the solved members and
  /// `sigma2_certified` is false (the statistical upper bound is reported).
  int sigma2_max_screened_solves = 512;
  /// Number of right-hand sides solved together.
  int solve_block = 64;
  /// Threads of the σ2 member solves (0 = std::thread::hardware_concurrency()).
  int threads = 0;
  /// Called about every 0.2 s during the σ2 member solves with (members done, members to solve);
  /// may be empty.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  /// Requested (Ctrl-C): the member solves stop; σ2 is then the largest over the members solved (a
  /// lower bound, not certified), the companions are skipped and the status is kInterrupted.
  CancelToken cancel;
  /// Seed of the screening probes (reproducible).
  unsigned sigma2_seed = 12345u;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// The frame with its matrices and factorisation, reusable for many load cases.
class FrameAnalysis {
 public:
  /// Validates the frame and section, assembles K, the axial rows of K^mb and B, and factorises.
  /// @throws InputError for an invalid/disconnected frame or degenerate section. A mechanism is
  /// not an exception: see ok()/message().
  FrameAnalysis(Frame frame, const BeamSection& section, const ComplianceOptions& options = {});

  [[nodiscard]] const Frame& frame() const noexcept { return frame_; }
  [[nodiscard]] const BeamSection& section() const noexcept { return section_; }
  [[nodiscard]] const SparseMatrix& stiffness() const noexcept { return K_; }
  /// Rows M_i^ax K^mb of eq. (29), n^mb × 6n^jt.
  [[nodiscard]] const SparseMatrix& axial_rows() const noexcept { return A_; }
  [[nodiscard]] const MatrixX& rigid_modes() const noexcept { return B_; }
  [[nodiscard]] const CompliancePseudoInverse& solver() const noexcept { return *solver_; }
  [[nodiscard]] bool ok() const noexcept { return solver_->ok(); }
  [[nodiscard]] const std::string& message() const noexcept { return solver_->message(); }
  [[nodiscard]] int num_joints() const noexcept { return frame_.num_joints(); }
  [[nodiscard]] int num_members() const noexcept { return frame_.num_members(); }

  /// v = K⁺P (eq. 23) for joint loads P (6n^jt × k).
  [[nodiscard]] MatrixX displacements(const MatrixX& P) const { return solver_->apply(P); }
  /// P = M^trᵀ f: joint forces f (3n^jt × k) to a load (6n^jt × k), eq. (27).
  [[nodiscard]] MatrixX forces_to_load(const MatrixX& f) const;
  /// P = M^rotᵀ m: joint moments m (3n^jt × k) to a load.
  [[nodiscard]] MatrixX moments_to_load(const MatrixX& m) const;
  /// Translational part M^tr v (3n^jt × k) and rotational part M^rot v of displacements.
  [[nodiscard]] MatrixX translations(const MatrixX& v) const;
  [[nodiscard]] MatrixX rotations(const MatrixX& v) const;
  /// Member axial loads M^ax K^mb v (n^mb × k), tension positive (eq. 29).
  [[nodiscard]] MatrixX axial_loads(const MatrixX& v) const { return A_ * v; }
  /// Orthogonal projector of force vectors (3n^jt) on the balanced ones (Σf = 0, Σ j × f = 0).
  [[nodiscard]] MatrixX balance_forces(const MatrixX& f) const;

 private:
  Frame frame_;
  BeamSection section_;
  SparseMatrix K_;
  SparseMatrix A_;
  MatrixX B_;
  MatrixX C_;  ///< orthonormal basis (3n^jt × 6) of the unbalanced force directions
  std::unique_ptr<CompliancePseudoInverse> solver_;
};

/// Results of `analyze`. Vectors are empty when status != kOptimal.
struct StructureResult {
  SolveStatus status = SolveStatus::kFailure;
  std::string message;
  int joints = 0;
  int members = 0;
  /// σ1 (eq. 28, m/N) and its worst-case unit force vector f (3n^jt, ‖f‖ = 1).
  double sigma1 = 0.0;
  VectorX sigma1_forces;
  /// σ2 (eq. 31, N/N), the worst member and its worst unit force vector (sign chosen so that
  /// the worst member is in compression: its axial load is −σ2).
  double sigma2 = 0.0;
  int worst_member = -1;
  VectorX sigma2_forces;
  /// Companion indicators after eq. (28): σ_max of M^rot K⁺ M^trᵀ (rad/N), M^tr K⁺ M^rotᵀ
  /// (m/(N m)), M^rot K⁺ M^rotᵀ (rad/(N m)). The first two are transposes (K⁺ symmetric), hence equal.
  double forces_to_rotations = 0.0;
  double moments_to_translations = 0.0;
  double moments_to_rotations = 0.0;
  /// How σ2 was obtained: "exact-all-members" or "screened-exact" (candidates computed exactly).
  std::string sigma2_method;
  int sigma2_members_solved = 0;
  /// True when σ2 is the maximum over all members: computed for all, or every skipped member's
  /// screening estimate is below the bound (at `sigma2_screen_sigmas` confidence).
  bool sigma2_certified = false;
  /// Upper bound on σ2 from the screening (= σ2 when computed for all members).
  double sigma2_upper_bound = 0.0;
  /// Work and diagnostics.
  int lanczos_operations = 0;
  long factor_nonzeros = 0;
  double rcond = 0.0;
  int pinned_joint = -1;
  double seconds_factor = 0.0;
  double seconds_sigma1 = 0.0;
  double seconds_sigma2 = 0.0;
  double seconds_companions = 0.0;
  double length_unit_m = 1.0;
};

/// Computes σ1 (eq. 28) by Lanczos on x ↦ M^tr K⁺ M^trᵀ x, σ2 (eq. 31) from the row norms
/// ‖M^tr K⁺ (M_i^ax K^mb)ᵀ‖ (K⁺ symmetric) with block solves, and the companions.
/// A mechanism gives status kInfeasible with the message; a Lanczos failure kFailure.
/// @throws InputError for invalid options.
[[nodiscard]] StructureResult analyze(const FrameAnalysis& fa, const StructureOptions& options = {});

/// Builds the frame of `config`, the tube section of its module parameters, and analyses it.
/// @throws InputError for a degenerate section (naming module.tube.<field>) or invalid options.
[[nodiscard]] StructureResult analyze_structure(const Configuration& config, const StructureOptions& options = {});

/// Convenience: the FrameAnalysis of a configuration (frame + tube section).
[[nodiscard]] std::unique_ptr<FrameAnalysis> make_frame_analysis(const Configuration& config,
                                                                 const StructureOptions& options = {});

}  // namespace dodeca::structure
