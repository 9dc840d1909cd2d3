#pragma once
/// @file Candidate scoring for configuration optimisation (Section V), outside any model.
///
/// A candidate is a list of ModuleSpec (lattice point, rotor index into H, spin) plus the module
/// parameters. Scoring validates it (distinct lattice points, connected, allowed rotors), checks
/// the constraints (DOF, layers, wake exclusion eq. 38, minimum authority per axis, hover
/// feasibility) and evaluates one objective:
///  - torque  : Program V.1's value, the radius (N m) of the largest torque-space ball around t^h
///              (Program III.3 with Q = S the projector on torque coordinates), u^h = M_tt⁺ t^h;
///  - thrust  : the same with Q the projector on force coordinates (N);
///  - ellipse : Program III.3 with Q = Q_s = diag(I₃/s, s I₃) (Section III.C);
///  - sigma1, sigma2 : the structural indicators of eqs. (28) and (31) (minimised);
///  - power   : hover power Σ_i (u^h_i)^{3/2} in units of one rotor at u = 1 (minimised).
/// Program III.3 is solved here by a group-minimax Lawson iteration that brackets the optimum
/// between two certified bounds (see `minimax_ellipse`); when n = rank the allocation is unique
/// (C = M_tt⁺) and the value is closed form.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/lawson.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/status.hpp"
#include "dodeca/types.hpp"

namespace dodeca::optimize {

/// Objectives of `dodeca optimize --objective`.
enum class Objective { kTorque, kThrust, kEllipse, kSigma1, kSigma2, kPower };

/// "torque", "thrust", "ellipse", "sigma1", "sigma2", "power".
[[nodiscard]] const char* to_string(Objective o) noexcept;
/// Parses an objective name. @throws InputError naming `--objective` and listing the valid names.
[[nodiscard]] Objective objective_from_string(const std::string& name);
/// True for the authority objectives (larger is better); false for sigma1, sigma2, power.
[[nodiscard]] bool is_maximised(Objective o) noexcept;

/// Radius of the rotor disc used by the wake model (m): the 39.3 cm propeller of the prototype.
inline constexpr double kWakeDiscRadius = 0.1965;

/// Which hover input u^h the authority programs use.
enum class HoverMode {
  kMinNorm,  ///< u^h = M_tt⁺ t^h (Section III.B.2, the default of docs/cli.md)
  kUniform,  ///< u^h = ū·1 with M_tt(ū·1) = t^h; candidates without such a ū are infeasible
};

/// A lower bound on the authority along one axis (or subspace) of Fig. 8.
struct MinAuthority {
  allocation::Subspace axis = allocation::Subspace::kTz;
  double value = 0.0;  ///< N or N m
};

/// Constraints of a configuration search (Sections V.B–V.E).
struct Constraints {
  int dof = 6;                      ///< required rank of M_tt (4, 5 or 6)
  int max_layers = 0;               ///< at most this many layers (0: no limit)
  bool wake = true;                 ///< wake exclusion (eq. 38) with the model of `in_wake`
  double wake_disc_radius_m = kWakeDiscRadius;
  /// Minimum authority per axis: the closed-form ball radius of Definition III.6 for the
  /// Moore–Penrose allocation C = M_tt⁺ (the allocation a flight stack uses by default).
  std::vector<MinAuthority> min_authority;
  /// Rotor directions allowed (indices into H). Default: the 10 upward ones (tilt < 90°).
  std::vector<int> allowed_rotors;
  /// Hover input of the authority objectives (kUniform is the restriction of the MIP model).
  HoverMode hover = HoverMode::kMinNorm;
  /// Structural constraint of eqs. (40)–(44) with c the hover load: ‖K⁺ c‖₂ ≤ this (metres and
  /// radians, all 6 DOF of every joint, as `hover_deflection`); 0 = off.
  double max_hover_deflection_m = 0.0;
  /// Reason the constraints are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// True if the lattice points (all but index `skip`, if ≥ 0) form one connected set
/// (Definition II.10). O(n²) neighbour tests with a bitmask search for n ≤ 64, the general
/// `connected_components` above: the search calls it for every candidate.
[[nodiscard]] bool is_connected(const std::vector<LatticePoint>& points, int skip = -1);
/// The same for the lattice points of a candidate's modules.
[[nodiscard]] bool is_connected(const std::vector<ModuleSpec>& modules, int skip = -1);

/// The 10 directions of H with positive vertical component (tilt 0°, 41.8°, 70.5°).
[[nodiscard]] const std::vector<int>& upward_rotors();

/// Options of the scoring.
struct ScoreOptions {
  double ellipse_s = 1.0;              ///< s of Q_s for the ellipse objective
  /// Lawson iteration for Program III.3: stop when (upper − lower) ≤ tolerance · upper.
  double minimax_tolerance = 1e-10;
  int minimax_max_iterations = 20000;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// The Lawson iteration lives in the allocation module (it is also the default back-end of
/// `dodeca allocate`); the search uses its result and warm-start types.
using allocation::LawsonHint;
using allocation::MinimaxResult;

/// Program III.3 by the certified Lawson iteration (allocation/lawson.hpp) with the scoring's
/// tolerance and iteration limit. @throws InputError if Q is not symmetric PSD (naming "Q").
[[nodiscard]] MinimaxResult minimax_ellipse(const allocation::PreparedProblem& p, const Matrix6& Q,
                                            const ScoreOptions& options, const LawsonHint* hint = nullptr);

/// Wake model (Section V.D, eq. 38). The wake of the module at p_y with rotor η is its rotor disc
/// (radius R, centre p_y, normal η) swept along −η: a half-infinite solid cylinder. The module at
/// p_x is in that wake when the cylinder meets x's disc for some orientation of x, i.e. when the
/// distance from p_x to the cylinder is < R (so that eq. 38, which involves only χ^p_x, is exact).
/// Positions in metres. Deviation: the paper does not define the wake geometry; this model is ours.
[[nodiscard]] bool in_wake(const Vector3& p_x_m, const Vector3& p_y_m, const Vector3& eta_y, double disc_radius_m);

/// Pairs (x, y) of module indices with x in the wake of y, for a candidate.
[[nodiscard]] std::vector<std::array<int, 2>> wake_violations(const std::vector<ModuleSpec>& modules,
                                                              const ModuleParams& params, double disc_radius_m);

/// Eq. (38) stopped at its first violation: the first pair of `wake_violations` (same order),
/// skipping the pairs whose wake source y (the module whose wake is tested) is `except_source`
/// (−1: none skipped); nothing if wake-free.
[[nodiscard]] std::optional<std::array<int, 2>> first_wake_violation(const std::vector<ModuleSpec>& modules,
                                                                     const ModuleParams& params, double disc_radius_m,
                                                                     int except_source = -1);

/// Eq. (38) for the wake of one module: the first pair (x, source) with module x in the wake of
/// module `source`; nothing if none.
[[nodiscard]] std::optional<std::array<int, 2>> first_wake_violation_from(const std::vector<ModuleSpec>& modules,
                                                                          const ModuleParams& params,
                                                                          double disc_radius_m, int source);

/// One column of M_tt (Fact II.6): thrust k_th η and torque k_to ε η + k_th p × η of a module with
/// rotor index `rotor` of H and spin ε at `centred_position_m` (metres, about the centre of mass).
[[nodiscard]] Wrench actuation_column(int rotor, Spin spin, const Vector3& centred_position_m, const ModuleParams& params);

/// Actuation matrix of a candidate (Fact II.6, positions centred, metres): the same as
/// dodeca::actuation_matrix of the Configuration, without building one.
[[nodiscard]] ActuationMatrix candidate_actuation(const std::vector<ModuleSpec>& modules, const ModuleParams& params);

/// Outcome of scoring one candidate.
struct Score {
  bool feasible = false;
  std::string reason;       ///< why infeasible (first violated constraint), empty if feasible
  double value = 0.0;       ///< objective value in its unit (N m, N, m/N, N/N, P/P_max)
  double merit = 0.0;       ///< value if maximised, −value if minimised (larger is better)
  double upper = 0.0;       ///< certified upper bound of `value` (authority objectives)
  int dof = 0;
  bool exact = false;       ///< value certified to ScoreOptions::minimax_tolerance
  /// The Lawson iteration stopped early because `upper` < LawsonHint::stop_below: `value` is only
  /// a lower bound and the candidate is known to be worse than the threshold.
  bool cut_off = false;
  /// Constraint violation of an infeasible candidate (0 if feasible), used by the search to walk
  /// towards feasibility: wake pairs + 2 |DOF deficit| + 3 (no hover) + excess layers + relative
  /// authority shortfalls + (HoverMode::kUniform) 10 × the uniform-hover wrench residual / weight
  /// + 1 − λ/d for a hover deflection d above λ = `max_hover_deflection_m` (below 1; counted only
  /// when every other constraint holds).
  double violation = 0.0;
};

/// The violation measure of Score::violation, computed for any candidate (0 if all constraints
/// hold; 1e6 if it is not a connected set of distinct lattice points).
[[nodiscard]] double violation_measure(const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                                       const Constraints& constraints);

/// Why a candidate is not a valid shape (distinct lattice points of the right parity, connected,
/// rotors in `constraints.allowed_rotors`, at most `max_layers` layers), or empty.
[[nodiscard]] std::string shape_error(const std::vector<ModuleSpec>& modules, const Constraints& constraints);

/// Checks of `score` a caller has already made, for a candidate that differs from a feasible
/// configuration in a known way (the search's moves); `score` skips them. A rotor change of
/// module y moves only y's own wake, a spin change none, so a rotor, spin or swap move needs the
/// wake of at most two modules checked, and the rotor × spin refits of a relocation share
/// everything but the moved module's wake.
struct KnownChecks {
  bool shape = false;  ///< `shape_error` is known empty
  /// With `shape`: every wake pair whose source is not listed here is known clear (−1: unused).
  std::array<int, 2> wake_sources{-1, -1};
};

/// Scores a candidate exactly (see file comment). Never throws for an invalid candidate: it is
/// reported infeasible with the reason. @throws InputError for invalid constraints/options.
[[nodiscard]] Score score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                          const Constraints& constraints, const ScoreOptions& options = {});

/// `score` with a Lawson warm start / early exit (authority objectives; ignored otherwise). On
/// return `hint->weights` holds the final weights of a feasible authority candidate (unchanged
/// otherwise). `stop_below` is in objective units (the radius).
[[nodiscard]] Score score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                          const Constraints& constraints, const ScoreOptions& options, LawsonHint* hint);

/// `score` with a hint, skipping the checks in `known` (a candidate that fails them is not
/// detected: the caller's claim is trusted).
[[nodiscard]] Score score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                          const Constraints& constraints, const ScoreOptions& options, LawsonHint* hint,
                          const KnownChecks& known);

/// ‖K⁺ c‖₂ of eq. (40)–(44): the deflection of the free frame (all 6 DOF of every joint) under
/// the hover load c of the modules at input u (their thrust k_th u_i η_i, rotor drag torque and
/// weight at their 20 vertex joints, `structure::module_joint_loads`), by the structure library's
/// sparse K⁺ solver. The scored candidates use u = the programs' u^h (M_tt⁺ t^h, or ū·1 for
/// HoverMode::kUniform as in the MIP). NaN if the frame is a mechanism or u has the wrong size.
[[nodiscard]] double hover_deflection(const Configuration& config, const VectorX& u);
/// The same at the hover input the programs use under `hover`: M_tt⁺ t^h (kMinNorm) or ū·1 with
/// ū from the vertical balance (kUniform; NaN without upward thrust). @throws InputError for an
/// invalid configuration.
[[nodiscard]] double hover_deflection(const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                                      HoverMode hover);

/// Cheap surrogate of `score` for pre-screening: identical constraints, authority objectives
/// evaluated with the Moore–Penrose allocation (a lower bound of the Program III.3 value).
[[nodiscard]] Score surrogate_score(const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                                    Objective objective, const Constraints& constraints,
                                    const ScoreOptions& options = {});

/// Independent re-check of a returned configuration, outside any model: validity by
/// Configuration::create, DOF by the vehicle model's SVD, wake by `wake_violations`, and the
/// objective recomputed by the allocation library (Program III.3 with Ipopt, `largest_ellipse`)
/// or the structure library (σ1, σ2) or the vehicle summary (hover power).
struct Verification {
  bool valid = false;              ///< Configuration::create accepted it
  std::string message;             ///< why not valid / not agreeing
  int dof = 0;
  int wake_violations = 0;
  double value = 0.0;              ///< objective recomputed by the allocation / structure code
  SolveStatus program_status = SolveStatus::kFailure;
};
/// Runs the re-check. Never throws for a bad configuration (valid = false with the message).
[[nodiscard]] Verification verify(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                                  const Constraints& constraints, const ScoreOptions& options = {});

/// A proven reason why no configuration of `n` modules satisfies `constraints`, or empty:
/// DOF > n (rank M_tt ≤ n), or a minimum authority above the bound Σ_j ‖M_j‖ (u_max − u_min)/2
/// with ‖M_j‖ ≤ k_th (forces) or k_to + k_th (n − 1) ℓ (torques, ℓ the neighbour distance in m).
[[nodiscard]] std::string infeasibility_reason(int n, const Constraints& constraints, const ModuleParams& params);

/// The matrix Q of Program III.3 for an authority objective (S_torque, S_thrust or Q_s).
[[nodiscard]] Matrix6 objective_Q(Objective o, const ScoreOptions& options);

}  // namespace dodeca::optimize
