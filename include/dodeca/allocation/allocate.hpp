#pragma once
/// @file One entry point for the four allocation methods of Section III.B (CLI `allocate`, report).

#include <string>

#include "dodeca/allocation/authority.hpp"
#include "dodeca/allocation/power.hpp"
#include "dodeca/allocation/programs.hpp"

namespace dodeca::allocation {

/// M_tt⁺ (Fact III.2), Program III.2, Program III.3 with Q_s (Section III.C), Program III.4.
enum class Method { kPinv, kSphere, kEllipse, kPower };
[[nodiscard]] const char* to_string(Method m) noexcept;
/// "pinv", "sphere", "ellipse" or "power". @throws InputError naming `--method` otherwise.
[[nodiscard]] Method method_from_string(const std::string& name);

/// Options of `allocate`.
struct AllocateOptions {
  Method method = Method::kSphere;
  double s = 1.0;                   ///< ellipse parameter of Q_s (method kEllipse)
  ProgramOptions program;           ///< solver, tolerance, limits
  std::optional<Matrix6> sigma;     ///< command covariance Σ (eq. 12); default default_command_covariance
};

/// Everything `dodeca allocate` reports.
struct AllocationSummary {
  Method method = Method::kSphere;
  ProgramResult result;  ///< C, status, solver, Fact III.1 residuals
  /// Radius for the method's own norm: the ellipse Q_s for kEllipse (1/s of Program III.3), the
  /// sphere (Program III.2) for the others — computed in closed form from C.
  double radius = 0.0;
  Authority authority;    ///< closed-form authority of C (authority.hpp)
  double max_avg_power = 0.0;  ///< eq. (15), max over modules, units of P_max (power.hpp)
  Matrix6 sigma = Matrix6::Zero();
};

/// Runs the chosen method. Solver outcomes are in result.status (not thrown).
/// @throws InputError for bad options (s ≤ 0, non-PSD Σ, csdp with power).
[[nodiscard]] AllocationSummary allocate(const PreparedProblem& p, const AllocateOptions& options);

}  // namespace dodeca::allocation
