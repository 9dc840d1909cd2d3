#pragma once
/// @file Average module power under Gaussian commands (eqs. 12–15) and Program III.4.
///
/// Units: the power of a rotor is modelled as P = P_max |u|^{3/2} (momentum theory, Section III.B.3),
/// P_max being the power at u = 1. All powers here are E(|u_i|^{3/2}), i.e. the average power of
/// module i divided by P_max (dimensionless, 1 = a rotor held at full input). This includes the
/// constant 2^{3/4} Γ(5/4)/√π that eq. (15) leaves out of its proportionality, so that for Σ → 0
/// the power tends to (u^h_i)^{3/2} (hover power).

#include "dodeca/allocation/problem.hpp"
#include "dodeca/allocation/programs.hpp"

namespace dodeca::allocation {

/// Above this z = μ²/(2v), eq. (15) is evaluated by its asymptotic series in 1/z: the Kummer form
/// 1F1(−3/4, 1/2, −z) is a difference of terms of size e^{z} and loses all precision, while the
/// truncation error of the series is then below e^{−z} ≈ 1e-13.
inline constexpr double kPowerAsymptoticZ = 30.0;

/// E|X|^{3/2} for X ~ N(μ, v) and its first two derivatives with respect to v (eqs. 14–15).
struct AbsoluteMoment {
  double value = 0.0;
  double d_v = 0.0;
  double d_vv = 0.0;
};

/// Implements eq. (15): E|X|^{3/2} = 2^{3/4}Γ(5/4)/√π · v^{3/4} ₁F₁(−3/4, 1/2, −μ²/(2v)) with Boost's
/// hypergeometric_1F1 (and its contiguous relations for the derivatives), switching to the
/// asymptotic series |μ|^{3/2} Σ_k (−3/4)_k (−1/4)_k / k! (2v/μ²)^k when μ²/(2v) > kPowerAsymptoticZ
/// (also for v = 0). @throws InputError if v < 0 or an argument is non-finite, or if μ = v = 0.
[[nodiscard]] AbsoluteMoment absolute_moment_3_2(double mu, double v);

/// The default command covariance Σ (eq. 12): diagonal, standard deviation 10 % of the hover
/// thrust ‖t^h‖ on each force axis and 10 % of ‖t^h‖ times the vehicle's characteristic arm
/// ℓ = ‖M_to‖_F / ‖M_th‖_F on each torque axis.
[[nodiscard]] Matrix6 default_command_covariance(const PreparedProblem& p);
/// Relative standard deviation used by default_command_covariance.
inline constexpr double kDefaultCommandStdFraction = 0.1;

/// Average power of every module (eq. 15 per module, in units of P_max) under u = u^h + C (t − t^h),
/// t ~ N(t^h, Σ). @throws InputError if C has the wrong size or Σ is not symmetric PSD ("Sigma").
[[nodiscard]] VectorX module_avg_power(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& Sigma);

/// The maximum over modules of module_avg_power (the objective λ of Program III.4).
[[nodiscard]] double max_avg_power(const PreparedProblem& p, const AllocationMatrix& C, const Matrix6& Sigma);

/// Program III.4: the proper C minimising the maximum average module power, with Ipopt and exact
/// derivatives (parametrisation C = D Kᵀ as for Program III.3). `s` of the result holds λ and
/// `radius` the sphere radius of the returned C. options.solver must be kIpopt (CSDP cannot
/// represent eq. 15). @throws InputError for a non-PSD Σ or solver = kCsdp.
[[nodiscard]] ProgramResult power_optimal(const PreparedProblem& p, const Matrix6& Sigma,
                                          const ProgramOptions& options = {});

}  // namespace dodeca::allocation
