#pragma once
/// @file Optimal allocation matrices: Programs III.2 (largest sphere) and III.3 (largest ellipse).
///
/// Exact reduction used by both back-ends. With K (6 × r) an orthonormal basis of range(M_tt),
/// every proper allocation matrix is C = D Kᵀ (so C H = C holds identically) and M_tt C = H
/// becomes the r² independent linear equations P D = I_r with P = Kᵀ M_tt (r × n, full row rank).
/// For module j the two rows of A (eq. 2) give the same left-hand side √(C_j Q⁺ C_jᵀ) and the
/// right-hand sides s (u_max − u^h_j) and s (u^h_j − u_min), so only the tighter one, with
/// margin_j = min(u_max − u^h_j, u^h_j − u_min) > 0, can bind. Program III.3 is therefore
///   minimise s  s.t.  P D = I_r,  ‖L d_jᵀ‖ ≤ margin_j s  (j = 0 … n−1),  W = Kᵀ Q⁺ K = Lᵀ L,
/// with d_j the j-th row of D. Ipopt solves it as the convex QCQP
///   minimise τ  s.t.  P D = I_r,  d_j W d_jᵀ − margin_j² τ ≤ 0    (τ = s², both sides squared,
/// which is exact because both sides are non-negative), with exact first and second derivatives;
/// CSDP solves the SOCP with each cone as the arrow LMI [[margin_j s I, x_j], [x_jᵀ, margin_j s]] ⪰ 0
/// after eliminating the equalities through a null-space basis of P.
/// The radius of the largest sphere/ellipse is r = 1/s.

#include <string>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/lawson.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

/// Which solver runs a program. kLawson (lawson.hpp, a certified bracket of the optimum) is the
/// fastest and the default for Programs III.2/III.3; Ipopt and CSDP are independent cross-checks.
/// Program III.4 has no Lawson form and always uses Ipopt unless kCsdp is asked (an error).
/// When the Lawson iteration stops at lawson_max_iterations short of the tolerance, Programs
/// III.2/III.3 are finished by Ipopt (the result then names "ipopt").
enum class Backend { kIpopt, kCsdp, kLawson };
[[nodiscard]] const char* to_string(Backend b) noexcept;
/// "lawson", "ipopt" or "csdp". @throws InputError naming `--solver` otherwise.
[[nodiscard]] Backend backend_from_string(const std::string& name);

/// Options of Programs III.2–III.4.
struct ProgramOptions {
  Backend solver = Backend::kLawson;
  /// Ipopt `tol` (scaled NLP error), CSDP `objtol`/`axtol`/`atytol` and the Lawson relative gap
  /// (upper − lower)/upper. The programs are scaled by σ_max(M_tt) so this is relative.
  double tolerance = 1e-10;
  int max_iterations = 1000;       ///< iteration limit of Ipopt (CSDP's easy_sdp has no such argument: its own limit)
  int lawson_max_iterations = 5000;  ///< iteration limit of the Lawson iteration (linear convergence), then Ipopt
  double max_seconds = 120.0;      ///< Ipopt CPU-time limit
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Result of an allocation program. `C` is always proper (Fact III.1) when status is kOptimal or
/// kFeasible: the solver's D is corrected onto P D = I_r by a minimum-norm step before C = D Kᵀ.
struct ProgramResult {
  AllocationMatrix C;              ///< n × 6 allocation matrix
  double s = 0.0;                  ///< objective s of Program III.2/III.3 (λ for Program III.4)
  double radius = 0.0;             ///< closed-form radius of the returned C (= 1/s at the optimum)
  SolveStatus status = SolveStatus::kFailure;
  std::string solver;              ///< "lawson", "ipopt", "csdp" or "closed-form" (unique allocation)
  std::string solver_status;       ///< the solver's own status text
  std::string message;             ///< human explanation when not optimal
  double seconds = 0.0;
  int iterations = 0;
  double gap = 0.0;                ///< CSDP relative duality gap; Ipopt final dual infeasibility; Lawson (upper − radius)/upper
  double upper = 0.0;              ///< Lawson: certified upper bound on the optimal radius (0 for the others)
  dynamics::ProperCheck proper;    ///< Fact III.1 residuals of C
};

/// Program III.2: the proper C maximising the radius of the sphere around t^h inside T_C.
/// @throws InputError if options are invalid.
[[nodiscard]] ProgramResult largest_sphere(const PreparedProblem& p, const ProgramOptions& options = {});

/// Program III.3: the proper C maximising the ellipse {√(tᵀQt) ≤ r} (Q symmetric PSD, 6 × 6).
/// @throws InputError naming "Q" if Q is not symmetric PSD or range(Q) ⊥ range(M_tt).
[[nodiscard]] ProgramResult largest_ellipse(const PreparedProblem& p, const Matrix6& Q,
                                            const ProgramOptions& options = {});

/// Q_s = diag(I₃/s, s I₃) of Section III.C (torques prioritised over thrusts by the ratio s).
/// @throws InputError naming "s" unless s is finite and > 0.
[[nodiscard]] Matrix6 ellipse_Qs(double s);

}  // namespace dodeca::allocation
