#include "dodeca/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "dodeca/allocation/pseudo_inverse.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
/// A range direction counts as present when ‖H e − e‖ is below this (unit vector e).
constexpr double kRangeMembership = 1e-6;
/// Duration (s) at the end of a run over which the final position error is taken.
constexpr double kFinalWindow = 1.0;

std::unique_ptr<Allocator> default_factory(const ActuationMatrix& M, const Wrench& t_h, double u_min, double u_max,
                                           const VectorX& u_h) {
  return make_pinv_allocator(M, t_h, u_min, u_max, u_h);
}

/// Can a vehicle with actuation M hover under the controller's mode? Returns "" or why not.
std::string flight_capability(const ActuationMatrix& M, ControlMode mode) {
  const Matrix6 H = allocation::range_projector(M);
  Wrench e = Wrench::Zero();
  for (int a = (mode == ControlMode::kFullyActuated ? 0 : 2); a < 6; ++a) {
    if (mode == ControlMode::kUnderactuated && (a == 0 || a == 1)) continue;
    e.setZero();
    e(a) = 1.0;
    if ((H * e - e).norm() > kRangeMembership) {
      static const char* names[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};
      return std::string("the actuation matrix cannot produce ") + names[a] + " independently";
    }
  }
  return {};
}

/// Hover input for the allocator: the pseudo-inverse one if it is inside the bounds, otherwise a
/// feasible one found by projections. Returns false if none exists.
bool hover_input(const ActuationMatrix& M, const Wrench& t_h, double u_min, double u_max, VectorX& u_h,
                 const std::vector<bool>& unused) {
  const HoverSearchOptions search;
  const double margin = search.margin_fraction * (u_max - u_min);
  u_h = allocation::pseudo_inverse(M) * t_h;
  bool inside = true;
  for (Eigen::Index i = 0; i < u_h.size(); ++i) {
    if (unused[static_cast<std::size_t>(i)]) continue;
    inside = inside && u_h(i) >= u_min + margin && u_h(i) <= u_max - margin;
  }
  if (inside) return true;
  return find_feasible_hover(M, t_h, u_min, u_max, u_h, search);
}

}  // namespace

const char* to_string(Scenario s) noexcept {
  switch (s) {
    case Scenario::kHover: return "hover";
    case Scenario::kStep: return "step";
    case Scenario::kYawStep: return "yaw-step";
    case Scenario::kTranslate: return "translate";
    case Scenario::kFailure: return "failure";
  }
  return "hover";
}

Scenario scenario_from_string(const std::string& s) {
  for (Scenario c : {Scenario::kHover, Scenario::kStep, Scenario::kYawStep, Scenario::kTranslate, Scenario::kFailure})
    if (s == to_string(c)) return c;
  throw InputError("--scenario: unknown scenario '" + s + "' (expected hover, step, yaw-step, translate or failure)");
}

std::string SimOptions::validate() const {
  auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(duration_s) || duration_s <= 0.0) return "duration_s: must be finite and > 0, got " + std::to_string(duration_s);
  if (bad(dt_s) || dt_s <= 0.0 || dt_s > 0.1) return "dt_s: must be in (0, 0.1], got " + std::to_string(dt_s);
  if (control_decimation < 1) return "control_decimation: must be >= 1, got " + std::to_string(control_decimation);
  if (bad(motor_time_constant_s) || motor_time_constant_s <= 0.0)
    return "motor_time_constant_s: must be finite and > 0, got " + std::to_string(motor_time_constant_s);
  if (bad(log_rate_hz) || log_rate_hz <= 0.0) return "log_rate_hz: must be > 0";
  if (bad(step_m) || bad(yaw_step_rad) || bad(step_time_s)) return "step: parameters must be finite";
  if (stats_start_fraction < 0.0 || stats_start_fraction >= 1.0) return "stats_start_fraction: must be in [0, 1)";
  if (const std::string w = wake.validate(); !w.empty()) return w;
  if (const std::string t = tuning.validate(); !t.empty()) return t;
  if (!disturbance.force_I.allFinite() || !disturbance.torque_B.allFinite()) return "disturbance: must be finite";
  for (std::size_t i = 0; i < events.size(); ++i)
    if (bad(events[i].time_s) || bad(events[i].mass_kg)) return "events[" + std::to_string(i) + "]: must be finite";
  return {};
}

Vector3 euler_rpy(const Matrix3& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))};
}

SimResult simulate(const PlantModel& plant, const SimOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError(why);
  if (const std::string why = plant.validate(); !why.empty()) throw InputError(why);
  const int n = plant.rotors();
  std::vector<SimEvent> events = opt.events;
  if (opt.scenario == Scenario::kFailure) {
    if (opt.failed_rotor < 0 || opt.failed_rotor >= n)
      throw InputError("failed_rotor: must be in [0, " + std::to_string(n - 1) + "], got " +
                       std::to_string(opt.failed_rotor));
    events.push_back({SimEvent::Kind::kRotorFailure, opt.step_time_s, opt.failed_rotor, 0.0});
  }
  for (std::size_t i = 0; i < events.size(); ++i)
    if (events[i].kind == SimEvent::Kind::kRotorFailure && (events[i].rotor < 0 || events[i].rotor >= n))
      throw InputError("events[" + std::to_string(i) + "].rotor: must be in [0, " + std::to_string(n - 1) + "]");
  std::sort(events.begin(), events.end(), [](const SimEvent& a, const SimEvent& b) { return a.time_s < b.time_s; });

  SimResult res;
  res.scenario = opt.scenario;
  res.duration_s = opt.duration_s;
  res.dof = degrees_of_freedom(plant.M_tt);
  res.mode = res.dof >= 6 ? ControlMode::kFullyActuated : ControlMode::kUnderactuated;
  res.wake_enabled = opt.wake.enabled;
  const AllocatorFactory factory = opt.allocator_factory ? opt.allocator_factory : AllocatorFactory(default_factory);

  Wrench t_h = Wrench::Zero();
  t_h(kFz) = plant.mass_kg * kGravity;
  if (const std::string why = flight_capability(plant.M_tt, res.mode); !why.empty()) {
    res.message = "cannot fly: " + why;
    return res;
  }
  VectorX u_h;
  if (!hover_input(plant.M_tt, t_h, plant.u_min, plant.u_max, u_h, std::vector<bool>(static_cast<std::size_t>(n), false))) {
    res.message = "cannot hover: no input within [u_min, u_max] produces the hover wrench";
    return res;
  }
  auto alloc = factory(plant.M_tt, t_h, plant.u_min, plant.u_max, u_h);
  res.allocator_name = alloc->name();
  res.hover_input_pinv_mean = alloc->hover_input().mean();
  ControllerGains gains = tune_gains(plant, *alloc, res.mode, opt.motor_time_constant_s, opt.tuning);
  res.gains = gains;
  FlightController ctrl(plant.mass_kg, plant.inertia_kgm2, std::move(alloc), gains);

  RigidBodyIntegrator body(plant, opt.motor_time_constant_s);
  VectorX w_wake = wake_effectiveness(plant, opt.wake);
  res.wake_effectiveness = w_wake;
  VectorX w_fail = VectorX::Ones(n);
  body.set_effectiveness(w_wake);

  RigidBodyState s;
  s.u = ctrl.allocator().hover_input().cwiseMax(plant.u_min).cwiseMin(plant.u_max);
  VectorX u_cmd = s.u;
  ExternalLoads loads;
  loads.force_I = opt.disturbance.force_I;
  loads.torque_B = opt.disturbance.torque_B;

  std::mt19937_64 rng(opt.noise.seed);
  std::normal_distribution<double> N01(0.0, 1.0);
  auto noise3 = [&](double sd) { return Vector3(sd * N01(rng), sd * N01(rng), sd * N01(rng)); };

  // Reference shaping: third-order critically damped filter at the axis' position bandwidth.
  Vector3 target = Vector3::Zero();
  double yaw_ref = 0.0;
  Reference ref;
  const Vector3 w_ref = gains.position_bandwidth;

  const long steps = static_cast<long>(std::llround(opt.duration_s / opt.dt_s));
  const long log_every = std::max(1L, static_cast<long>(std::llround(1.0 / (opt.log_rate_hz * opt.dt_s))));
  const double stats_start = opt.stats_start_fraction * opt.duration_s;
  std::vector<bool> failed(static_cast<std::size_t>(n), false);
  std::size_t next_event = 0;
  std::vector<std::pair<double, int>> pending_realloc;

  double sum_u = 0.0, sum_u2 = 0.0;
  long count_u = 0;
  VectorX sum_rotor = VectorX::Zero(n);
  VectorX count_rotor = VectorX::Zero(n);
  long control_steps = 0, saturated_steps = 0;
  SimMetrics& mt = res.metrics;
  double final_err = 0.0, yaw_sq = 0.0;
  long yaw_count = 0;
  bool diverged = false;
  bool cannot_fly = false;
  Measurement meas;

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * opt.dt_s;
    // --- scheduled events
    while (next_event < events.size() && events[next_event].time_s <= t) {
      const SimEvent& ev = events[next_event++];
      if (ev.kind == SimEvent::Kind::kRotorFailure) {
        const auto r = static_cast<std::size_t>(ev.rotor);
        if (!failed[r]) {
          failed[r] = true;
          w_fail(ev.rotor) = 0.0;
          res.failed_rotors.push_back(ev.rotor);
          body.set_effectiveness(w_wake.cwiseProduct(w_fail));
          pending_realloc.emplace_back(t + opt.failure_detection_s, ev.rotor);
        }
      } else {
        loads.extra_mass_kg += ev.mass_kg;
      }
    }
    // --- re-allocation after detection (failure analysis: can the rest still fly?)
    while (!pending_realloc.empty() && pending_realloc.front().first <= t) {
      pending_realloc.erase(pending_realloc.begin());
      ActuationMatrix M = plant.M_tt * w_fail.asDiagonal();
      const int dof = degrees_of_freedom(M);
      const ControlMode mode = dof >= 6 ? ControlMode::kFullyActuated : ControlMode::kUnderactuated;
      std::ostringstream msg;
      if (const std::string why = flight_capability(M, mode); !why.empty()) {
        msg << "after the failure (rank of M_tt now " << dof << ") " << why << "; the vehicle cannot keep flying";
        cannot_fly = true;
      } else if (VectorX uh; !hover_input(M, t_h, plant.u_min, plant.u_max, uh, failed)) {
        msg << "after the failure no input of the remaining rotors produces the hover wrench; the vehicle cannot keep "
               "flying";
        cannot_fly = true;
      } else {
        for (int i = 0; i < n; ++i)
          if (failed[static_cast<std::size_t>(i)]) uh(i) = plant.u_min;
        auto a = factory(M, t_h, plant.u_min, plant.u_max, uh);
        ControllerGains g = tune_gains(plant, *a, mode, opt.motor_time_constant_s, opt.tuning);
        ctrl.replace_allocator(std::move(a), g);
        res.reallocated = true;
        msg << "re-allocated over " << (n - static_cast<int>(res.failed_rotors.size())) << " rotors (" << dof
            << "DOF, " << to_string(mode) << ") after the failure of rotor";
        for (int r : res.failed_rotors) msg << ' ' << r;
      }
      res.message = msg.str();
    }
    // --- reference
    if (t >= opt.step_time_s) {
      if (opt.scenario == Scenario::kStep) target = Vector3(0.0, 0.0, opt.step_m);
      if (opt.scenario == Scenario::kTranslate) target = Vector3(opt.step_m, 0.0, 0.0);
      if (opt.scenario == Scenario::kYawStep) yaw_ref = opt.yaw_step_rad;
    }
    ref.yaw = yaw_ref;
    // --- metrics on the true state
    const Matrix3 R = s.q.toRotationMatrix();
    const double pos_err = (s.x - ref.x).norm();
    const double tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
    if (!s.x.allFinite() || !s.v.allFinite() || !s.omega.allFinite() || pos_err > opt.divergence_position_m ||
        tilt > opt.divergence_tilt_rad) {
      diverged = true;
      std::ostringstream msg;
      msg << "diverged at t = " << t << " s (position error " << pos_err << " m, tilt " << tilt * kRadToDeg << " deg)";
      res.message = res.message.empty() ? msg.str() : res.message + "; " + msg.str();
      break;
    }
    mt.max_position_error_m = std::max(mt.max_position_error_m, pos_err);
    mt.max_tilt_deg = std::max(mt.max_tilt_deg, tilt * kRadToDeg);
    const Vector3 rpy = euler_rpy(R);
    double yaw_err = std::remainder(rpy(2) - yaw_ref, 2.0 * std::numbers::pi);
    mt.max_yaw_error_deg = std::max(mt.max_yaw_error_deg, std::abs(yaw_err) * kRadToDeg);
    yaw_sq += yaw_err * yaw_err;
    ++yaw_count;
    if (t >= opt.duration_s - kFinalWindow) final_err = std::max(final_err, pos_err);
    if (t >= stats_start) {
      for (int i = 0; i < n; ++i) {
        if (failed[static_cast<std::size_t>(i)]) continue;
        const double ui = s.u(i);
        sum_u += ui;
        sum_u2 += ui * ui;
        ++count_u;
        sum_rotor(i) += ui;
        count_rotor(i) += 1.0;
      }
    }
    if (k % log_every == 0) {
      SimSample smp;
      smp.t = t;
      smp.x = s.x;
      smp.x_ref = ref.x;
      smp.rpy_deg = rpy * kRadToDeg;
      smp.yaw_ref_deg = yaw_ref * kRadToDeg;
      smp.u = s.u;
      smp.saturated = ctrl.last_flags().saturated;
      res.samples.push_back(std::move(smp));
    }
    if (k == steps) break;
    // --- control
    if (k % opt.control_decimation == 0) {
      meas.x = s.x;
      meas.v = s.v;
      meas.q = s.q;
      meas.omega = s.omega;
      if (opt.noise.enabled) {
        meas.x += noise3(opt.noise.position_std_m);
        meas.v += noise3(opt.noise.velocity_std_mps);
        const Vector3 dth = noise3(opt.noise.attitude_std_rad);
        meas.q = (s.q * Eigen::Quaterniond(Eigen::AngleAxisd(dth.norm(), dth.norm() > 0 ? Vector3(dth.normalized())
                                                                                         : Vector3::UnitZ())))
                     .normalized();
        meas.omega += noise3(opt.noise.rate_std_radps);
      }
      ctrl.update(ref, meas, opt.dt_s * opt.control_decimation, u_cmd);
      for (int i = 0; i < n; ++i)
        if (failed[static_cast<std::size_t>(i)]) u_cmd(i) = plant.u_min;
      ++control_steps;
      if (ctrl.last_flags().saturated) ++saturated_steps;
      const double att_err = rotation_angle(ctrl.desired_attitude(), R) * kRadToDeg;
      if (t > 0.0 || opt.scenario != Scenario::kYawStep) mt.max_attitude_error_deg = std::max(mt.max_attitude_error_deg, att_err);
    }
    body.step(s, u_cmd, loads, opt.dt_s);
    // --- shaped reference (explicit Euler of the jerk filter, axis by axis)
    for (int a = 0; a < 3; ++a) {
      const double w = w_ref(a);
      const double jerk = w * w * w * (target(a) - ref.x(a)) - 3.0 * w * w * ref.v(a) - 3.0 * w * ref.a(a);
      ref.x(a) += opt.dt_s * ref.v(a);
      ref.v(a) += opt.dt_s * ref.a(a);
      ref.a(a) += opt.dt_s * jerk;
    }
  }

  // --- summary statistics
  if (count_u > 0) {
    mt.mean_motor_input = sum_u / static_cast<double>(count_u);
    const double var = sum_u2 / static_cast<double>(count_u) - mt.mean_motor_input * mt.mean_motor_input;
    mt.motor_input_std = std::sqrt(std::max(var, 0.0));
  }
  mt.mean_input_per_rotor = VectorX::Zero(n);
  for (int i = 0; i < n; ++i)
    if (count_rotor(i) > 0) mt.mean_input_per_rotor(i) = sum_rotor(i) / count_rotor(i);
  mt.saturated_fraction = control_steps > 0 ? static_cast<double>(saturated_steps) / static_cast<double>(control_steps) : 0.0;
  mt.final_position_error_m = final_err;
  mt.yaw_rms_error_deg = yaw_count > 0 ? std::sqrt(yaw_sq / static_cast<double>(yaw_count)) * kRadToDeg : 0.0;
  // Step response figures from the recorded samples.
  int axis = -1;
  double step = 0.0;
  if (opt.scenario == Scenario::kStep) { axis = 2; step = opt.step_m; }
  if (opt.scenario == Scenario::kTranslate) { axis = 0; step = opt.step_m; }
  if (opt.scenario == Scenario::kYawStep) { axis = 3; step = opt.yaw_step_rad * kRadToDeg; }
  if (axis >= 0 && step != 0.0 && !res.samples.empty()) {
    auto value = [&](const SimSample& sm) { return axis == 3 ? sm.rpy_deg(2) : sm.x(axis); };
    double last_out = -1.0, t10 = -1.0, t90 = -1.0, peak = 0.0;
    for (const SimSample& sm : res.samples) {
      if (sm.t < opt.step_time_s) continue;
      const double y = value(sm) / step;  // normalised progress toward the step
      if (std::abs(y - 1.0) > opt.settling_band) last_out = sm.t;
      if (t10 < 0.0 && y >= 0.1) t10 = sm.t;
      if (t90 < 0.0 && y >= 0.9) t90 = sm.t;
      peak = std::max(peak, y);
    }
    const double t_end = res.samples.back().t;
    mt.settling_time_s = (last_out < t_end && !diverged) ? std::max(0.0, last_out - opt.step_time_s) : -1.0;
    if (last_out < 0.0) mt.settling_time_s = 0.0;
    mt.overshoot_percent = std::max(0.0, (peak - 1.0) * 100.0);
    mt.rise_time_s = (t10 >= 0.0 && t90 >= 0.0) ? t90 - t10 : -1.0;
  }
  mt.stable = !diverged && !cannot_fly && final_err <= opt.final_position_tolerance_m;
  if (!diverged && !cannot_fly && !mt.stable) {
    std::ostringstream msg;
    msg << "not settled: final position error " << final_err << " m";
    res.message = res.message.empty() ? msg.str() : res.message + "; " + msg.str();
  }
  return res;
}

}  // namespace dodeca::sim
