#include "dodeca/sim/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dodeca/config/module_params.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::sim {
namespace {

/// Bisection steps for the authority-limited bandwidth (2^-60 relative: exact to double).
constexpr int kBisectionSteps = 60;

/// Rate-loop PI gains for closed-loop poles (s + ω)²(s + 1/τ − 2ω) of the plant J s (τ s + 1):
/// characteristic polynomial s³ + s²/τ + (k_rate/τ) s + ki_rate/τ.
void rate_gains(double w, double tau, double& k_rate, double& ki_rate) {
  const double p = 1.0 / tau - 2.0 * w;
  k_rate = tau * (w * w + 2.0 * w * p);
  ki_rate = tau * w * w * p;
}

/// Force-loop PID gains (per unit mass) for poles (s + ω)³(s + 1/τ − 3ω) of m s² (τ s + 1):
/// characteristic polynomial s⁴ + s³/τ + (kd/τ) s² + (kp/τ) s + ki/τ.
void force_gains(double w, double tau, double& kp, double& kd, double& ki) {
  const double q = 1.0 / tau - 3.0 * w;
  kd = tau * (3.0 * w * w + 3.0 * w * q);
  kp = tau * (w * w * w + 3.0 * w * w * q);
  ki = tau * w * w * w * q;
}

/// Largest ω in (0, w_max] with demand(ω) ≤ limit (demand increasing in ω); sets `limited`.
template <class F>
double limit_bandwidth(double w_max, double limit, F demand, bool& limited) {
  limited = false;
  if (demand(w_max) <= limit) return w_max;
  limited = true;
  double lo = 0.0, hi = w_max;
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (lo + hi);
    (demand(mid) <= limit ? lo : hi) = mid;
  }
  return lo;
}

Vector3 vee(const Matrix3& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

}  // namespace

const char* to_string(ControlMode m) noexcept {
  return m == ControlMode::kFullyActuated ? "fully-actuated" : "underactuated";
}

std::string TuningOptions::validate() const {
  auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!pos(rate_pole_factor) || rate_pole_factor > 0.5)
    return "tuning.rate_pole_factor: must be in (0, 0.5], got " + std::to_string(rate_pole_factor);
  if (!pos(force_pole_factor) || force_pole_factor > 1.0 / 3.0)
    return "tuning.force_pole_factor: must be in (0, 1/3], got " + std::to_string(force_pole_factor);
  if (!pos(attitude_separation)) return "tuning.attitude_separation: must be > 0";
  if (!pos(position_separation)) return "tuning.position_separation: must be > 0";
  if (!pos(nominal_attitude_error_rad)) return "tuning.nominal_attitude_error_rad: must be > 0";
  if (!pos(nominal_position_error_m)) return "tuning.nominal_position_error_m: must be > 0";
  if (!pos(authority_fraction) || authority_fraction > 1.0)
    return "tuning.authority_fraction: must be in (0, 1], got " + std::to_string(authority_fraction);
  if (!pos(max_tilt_rad) || max_tilt_rad >= 1.5) return "tuning.max_tilt_rad: must be in (0, 1.5)";
  if (!pos(max_integral_accel)) return "tuning.max_integral_accel: must be > 0";
  if (!pos(max_rate_integral_fraction)) return "tuning.max_rate_integral_fraction: must be > 0";
  return {};
}

double axis_authority(const Allocator& alloc, int axis, double u_min, double u_max) {
  const auto& C = alloc.matrix();
  const auto& u_h = alloc.hover_input();
  double a = std::numeric_limits<double>::infinity();
  // Rows of rotors the allocation does not use (failed ones: zero columns of M_tt) come out of
  // the SVD at round-off level; they do not limit the authority.
  // An axis outside range(M_tt) has a round-off column: no authority.
  const double c_max = C.cwiseAbs().maxCoeff();
  if (!(C.col(axis).cwiseAbs().maxCoeff() > tol::kRankRelative * c_max)) return 0.0;
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    const double c = std::abs(C(i, axis));
    if (c <= tol::kRankRelative * c_max) continue;
    const double margin = std::min(u_max - u_h(i), u_h(i) - u_min);
    a = std::min(a, std::max(margin, 0.0) / c);
  }
  return std::isfinite(a) ? a : 0.0;
}

ControllerGains tune_gains(const PlantModel& plant, const Allocator& alloc, ControlMode mode,
                           double tau, const TuningOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError(why);
  if (!(tau > 0.0)) throw InputError("motor_time_constant_s: must be > 0, got " + std::to_string(tau));
  ControllerGains g;
  g.mode = mode;
  g.max_tilt_rad = opt.max_tilt_rad;
  g.max_lateral_accel = kGravity * std::tan(opt.max_tilt_rad);
  g.max_integral_accel = opt.max_integral_accel;
  g.max_rate_integral_fraction = opt.max_rate_integral_fraction;
  const double m = plant.mass_kg;
  for (int a = 0; a < 3; ++a) {
    g.torque_authority(a) = axis_authority(alloc, kTx + a, plant.u_min, plant.u_max);
    g.force_authority(a) = axis_authority(alloc, kFx + a, plant.u_min, plant.u_max);
  }
  // Attitude/rate loops, per body axis.
  const double e_att = opt.nominal_attitude_error_rad;
  for (int a = 0; a < 3; ++a) {
    const double J = plant.inertia_kgm2(a, a);
    auto demand = [&](double w) {
      double kr = 0, ki = 0;
      rate_gains(w, tau, kr, ki);
      return J * kr * (w / opt.attitude_separation) * e_att;
    };
    bool limited = false;
    const double w = limit_bandwidth(opt.rate_pole_factor / tau, opt.authority_fraction * g.torque_authority(a),
                                     demand, limited);
    g.torque_limited[static_cast<std::size_t>(a)] = limited;
    g.rate_bandwidth(a) = w;
    rate_gains(w, tau, g.k_rate(a), g.ki_rate(a));
    g.k_att(a) = w / opt.attitude_separation;
  }
  // Position loops.
  const double e_pos = opt.nominal_position_error_m;
  for (int a = 0; a < 3; ++a) {
    const bool force_loop = (a == 2) || mode == ControlMode::kFullyActuated;
    bool limited = false;
    double w = 0.0;
    if (force_loop) {
      // PID on m s² (τ s + 1), authority: the allocation's force margin on this axis.
      auto demand = [&](double ww) {
        double kp = 0, kd = 0, ki = 0;
        force_gains(ww, tau, kp, kd, ki);
        return m * kp * e_pos;
      };
      w = limit_bandwidth(opt.force_pole_factor / tau, opt.authority_fraction * g.force_authority(a), demand,
                          limited);
      force_gains(w, tau, g.kp_pos(a), g.kd_pos(a), g.ki_pos(a));
    } else {
      // 4DOF lateral: the attitude loop acts as the actuator; triple pole of the PID on 1/s²,
      // authority: the tilt-limited acceleration g tan(max tilt).
      const double w_max = std::min(g.k_att(0), g.k_att(1)) / opt.position_separation;
      auto demand = [&](double ww) { return 3.0 * ww * ww * e_pos; };
      w = limit_bandwidth(w_max, opt.authority_fraction * g.max_lateral_accel, demand, limited);
      g.kd_pos(a) = 3.0 * w;
      g.kp_pos(a) = 3.0 * w * w;
      g.ki_pos(a) = w * w * w;
    }
    g.force_limited[static_cast<std::size_t>(a)] = limited;
    g.position_bandwidth(a) = w;
  }
  return g;
}

Eigen::VectorXcd attitude_axis_poles(double k_att, double k_rate, double ki_rate, double tau) {
  // Companion matrix of s⁴ + s³/τ + (k_rate/τ) s² + ((k_rate k_att + ki_rate)/τ) s + ki_rate k_att/τ.
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  const double c[4] = {1.0 / tau, k_rate / tau, (k_rate * k_att + ki_rate) / tau, ki_rate * k_att / tau};
  for (int i = 0; i < 4; ++i) A(0, i) = -c[i];
  for (int i = 1; i < 4; ++i) A(i, i - 1) = 1.0;
  return Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues();
}

Vector3 attitude_error(const Matrix3& R_d, const Matrix3& R) {
  return 0.5 * vee(R_d.transpose() * R - R.transpose() * R_d);
}

double rotation_angle(const Matrix3& R_a, const Matrix3& R_b) {
  const double c = 0.5 * ((R_a.transpose() * R_b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

FlightController::FlightController(double mass_kg, const Matrix3& inertia_kgm2, std::unique_ptr<Allocator> alloc,
                                   ControllerGains gains)
    : m_(mass_kg), J_(inertia_kgm2), alloc_(std::move(alloc)), gains_(gains) {
  if (!alloc_) throw InputError("controller.allocator: must not be null");
}

void FlightController::replace_allocator(std::unique_ptr<Allocator> alloc, ControllerGains gains) {
  if (!alloc) throw InputError("controller.allocator: must not be null");
  alloc_ = std::move(alloc);
  gains_ = gains;
}

void FlightController::update(const Reference& ref, const Measurement& meas, double dt, VectorX& u_cmd) {
  const ControllerGains& g = gains_;
  const Matrix3 R = meas.q.toRotationMatrix();
  const Vector3 e3(0.0, 0.0, 1.0);
  // --- position loop (PID + acceleration feed-forward), inertial frame
  const Vector3 e_x = ref.x - meas.x;
  const Vector3 e_v = ref.v - meas.v;
  const bool sat = flags_.saturated;
  if (!sat) int_pos_ += e_x * dt;  // conditional integration (anti-windup)
  Vector3 a_int = g.ki_pos.cwiseProduct(int_pos_);
  for (int a = 0; a < 3; ++a) {
    if (std::abs(a_int(a)) > g.max_integral_accel && g.ki_pos(a) > 0.0) {
      a_int(a) = std::copysign(g.max_integral_accel, a_int(a));
      int_pos_(a) = a_int(a) / g.ki_pos(a);
    }
  }
  Vector3 a_cmd = ref.a + g.kp_pos.cwiseProduct(e_x) + g.kd_pos.cwiseProduct(e_v) + a_int;
  const Matrix3 R_yaw = Eigen::AngleAxisd(ref.yaw, e3).toRotationMatrix();
  Wrench t = Wrench::Zero();
  if (g.mode == ControlMode::kUnderactuated) {
    // Desired attitude from the desired acceleration: body z along m (a + g e3), tilt-limited.
    const double lat = a_cmd.head<2>().norm();
    if (lat > g.max_lateral_accel) a_cmd.head<2>() *= g.max_lateral_accel / lat;
    Vector3 f_I = m_ * (a_cmd + kGravity * e3);
    if (f_I.z() < 0.0) f_I.z() = 0.0;
    Vector3 b3 = f_I.norm() > 0.0 ? Vector3(f_I.normalized()) : e3;
    const double tilt = std::acos(std::clamp(b3.z(), -1.0, 1.0));
    if (tilt > g.max_tilt_rad) {
      const Vector3 h(b3.x(), b3.y(), 0.0);
      b3 = std::cos(g.max_tilt_rad) * e3 + std::sin(g.max_tilt_rad) * h.normalized();
    }
    const Vector3 b1c = R_yaw.col(0);
    Vector3 b2 = b3.cross(b1c);
    b2.normalize();
    const Vector3 b1 = b2.cross(b3);
    R_d_.col(0) = b1;
    R_d_.col(1) = b2;
    R_d_.col(2) = b3;
    t(kFz) = std::max(0.0, f_I.dot(R.col(2)));
  } else {
    // Fully actuated: level attitude with the reference yaw; 3-D force in the body frame.
    R_d_ = R_yaw;
    t.head<3>() = R.transpose() * (m_ * (a_cmd + kGravity * e3));
  }
  // --- attitude loop (P) → rate loop (PI) with gyroscopic compensation
  const Vector3 e_R = attitude_error(R_d_, R);
  const Vector3 omega_d = -g.k_att.cwiseProduct(e_R);
  const Vector3 e_w = omega_d - meas.omega;
  if (!sat) int_rate_ += e_w * dt;
  for (int a = 0; a < 3; ++a) {
    const double lim_t = g.max_rate_integral_fraction * g.torque_authority(a);
    const double k = J_(a, a) * g.ki_rate(a);
    if (k > 0.0 && std::abs(k * int_rate_(a)) > lim_t) int_rate_(a) = std::copysign(lim_t / k, int_rate_(a));
  }
  t.tail<3>() = J_ * (g.k_rate.cwiseProduct(e_w) + g.ki_rate.cwiseProduct(int_rate_)) +
                meas.omega.cross(J_ * meas.omega);
  wrench_ = t;
  flags_ = alloc_->allocate(t, u_cmd);
}

}  // namespace dodeca::sim
