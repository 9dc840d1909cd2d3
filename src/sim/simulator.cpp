#include "dodeca/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "dodeca/dynamics/pseudo_inverse.hpp"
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
  const Matrix6 H = dynamics::range_projector(M);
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
  u_h = dynamics::pseudo_inverse(M) * t_h;
  bool inside = true;
  for (Eigen::Index i = 0; i < u_h.size(); ++i) {
    if (unused[static_cast<std::size_t>(i)]) continue;
    inside = inside && u_h(i) >= u_min + margin && u_h(i) <= u_max - margin;
  }
  if (inside) return true;
  return find_feasible_hover(M, t_h, u_min, u_max, u_h, search);
}


/// Failure events of the options (the failure scenario adds its own), checked and sorted by time.
std::vector<SimEvent> scheduled_events(int n, const SimOptions& opt) {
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
  return events;
}

/// Steps between two looks at the cancel token (1 s of flight at 1 kHz: a prompt Ctrl-C).
constexpr long kCancelPollSteps = 1000;

/// Sums over the run for the summary statistics of SimMetrics.
struct RunningStats {
  double sum_u = 0.0, sum_u2 = 0.0;
  long count_u = 0;
  VectorX sum_rotor, count_rotor;
  long control_steps = 0, saturated_steps = 0;
  double final_err = 0.0, yaw_sq = 0.0;
  long yaw_count = 0;
};

/// One closed-loop run: the plant integrated at dt, the controller every control_decimation
/// steps, events and re-allocation, the shaped reference, metrics and the recorded samples.
class FlightRun {
 public:
  FlightRun(const PlantModel& plant, const SimOptions& opt, std::vector<SimEvent> events, AllocatorFactory factory,
            const Wrench& t_h, std::unique_ptr<Allocator> alloc, const ControllerGains& gains, SimResult& res)
      : plant_(plant), opt_(opt), n_(plant.rotors()), events_(std::move(events)), factory_(std::move(factory)), t_h_(t_h),
        res_(res), ctrl_(plant.mass_kg, plant.inertia_kgm2, std::move(alloc), gains),
        body_(make_body_engine(opt.engine, plant, opt.motor_time_constant_s, opt.mujoco_model)), w_fail_(VectorX::Ones(n_)), rng_(opt.noise.seed),
        w_ref_(gains.position_bandwidth), failed_(static_cast<std::size_t>(n_), false) {
    w_wake_ = wake_effectiveness(plant, opt.wake);
    res_.wake_effectiveness = w_wake_;
    body_->set_effectiveness(w_wake_);
    s_.u = ctrl_.allocator().hover_input().cwiseMax(plant.u_min).cwiseMin(plant.u_max);
    u_cmd_ = s_.u;
    loads_.force_I = opt.disturbance.force_I;
    loads_.torque_B = opt.disturbance.torque_B;
    stats_.sum_rotor = VectorX::Zero(n_);
    stats_.count_rotor = VectorX::Zero(n_);
  }

  /// Integrates to the end of the run or until it diverges.
  void fly() {
    const long steps = static_cast<long>(std::llround(opt_.duration_s / opt_.dt_s));
    const long log_every = std::max(1L, static_cast<long>(std::llround(1.0 / (opt_.log_rate_hz * opt_.dt_s))));
    const long progress_every = std::max(1L, steps / 100);
    for (long k = 0; k <= steps; ++k) {
      if (k % kCancelPollSteps == 0 && opt_.cancel.requested()) {
        res_.interrupted = true;
        std::ostringstream m;
        m << "interrupted at t = " << static_cast<double>(k) * opt_.dt_s << " s of " << opt_.duration_s << " s: partial";
        append_message(m.str());
        break;
      }
      if (opt_.progress && k % progress_every == 0)
        opt_.progress(static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(steps));
      const double t = static_cast<double>(k) * opt_.dt_s;
      apply_events(t);
      reallocate_due(t);
      update_reference(t);
      if (!observe(t, k % log_every == 0)) break;
      if (k == steps) break;
      if (k % opt_.control_decimation == 0) control(t);
      body_->step(s_, u_cmd_, loads_, opt_.dt_s);
      shape_reference();
    }
    // The last sample closes the kept series even when the decimation would have dropped it.
    if (last_.u.size() > 0 && (res_.samples.empty() || res_.samples.back().t != last_.t)) res_.samples.push_back(last_);
    if (opt_.progress && !res_.interrupted) opt_.progress(static_cast<std::uint64_t>(steps), static_cast<std::uint64_t>(steps));
  }

  /// The summary statistics and the step-response figures of SimMetrics, and the stability verdict.
  void summarise() {
    SimMetrics& mt = res_.metrics;
    if (stats_.count_u > 0) {
      mt.mean_motor_input = stats_.sum_u / static_cast<double>(stats_.count_u);
      const double var = stats_.sum_u2 / static_cast<double>(stats_.count_u) - mt.mean_motor_input * mt.mean_motor_input;
      mt.motor_input_std = std::sqrt(std::max(var, 0.0));
    }
    mt.mean_input_per_rotor = VectorX::Zero(n_);
    for (int i = 0; i < n_; ++i)
      if (stats_.count_rotor(i) > 0) mt.mean_input_per_rotor(i) = stats_.sum_rotor(i) / stats_.count_rotor(i);
    mt.saturated_fraction = stats_.control_steps > 0
                                ? static_cast<double>(stats_.saturated_steps) / static_cast<double>(stats_.control_steps)
                                : 0.0;
    mt.final_position_error_m = stats_.final_err;
    mt.yaw_rms_error_deg = stats_.yaw_count > 0 ? std::sqrt(stats_.yaw_sq / static_cast<double>(stats_.yaw_count)) * kRadToDeg : 0.0;
    step_response();
    mt.stable = !diverged_ && !cannot_fly_ && stats_.final_err <= opt_.final_position_tolerance_m;
    if (!diverged_ && !cannot_fly_ && !mt.stable) {
      std::ostringstream msg;
      msg << "not settled: final position error " << stats_.final_err << " m";
      append_message(msg.str());
    }
  }

 private:
  void append_message(const std::string& m) { res_.message = res_.message.empty() ? m : res_.message + "; " + m; }

  /// Scheduled events due at t: rotor failures (effectiveness 0, re-allocation after the
  /// detection delay) and payload changes.
  void apply_events(double t) {
    while (next_event_ < events_.size() && events_[next_event_].time_s <= t) {
      const SimEvent& ev = events_[next_event_++];
      if (ev.kind != SimEvent::Kind::kRotorFailure) {
        loads_.extra_mass_kg += ev.mass_kg;
        continue;
      }
      const auto r = static_cast<std::size_t>(ev.rotor);
      if (failed_[r]) continue;
      failed_[r] = true;
      w_fail_(ev.rotor) = 0.0;
      res_.failed_rotors.push_back(ev.rotor);
      body_->set_effectiveness(w_wake_.cwiseProduct(w_fail_));
      pending_realloc_.emplace_back(t + opt_.failure_detection_s, ev.rotor);
    }
  }

  /// Re-allocation after detection (failure analysis: can the rest still fly?).
  void reallocate_due(double t) {
    while (!pending_realloc_.empty() && pending_realloc_.front().first <= t) {
      pending_realloc_.erase(pending_realloc_.begin());
      ActuationMatrix M = plant_.M_tt * w_fail_.asDiagonal();
      const int dof = degrees_of_freedom(M);
      const ControlMode mode = dof >= 6 ? ControlMode::kFullyActuated : ControlMode::kUnderactuated;
      std::ostringstream msg;
      if (const std::string why = flight_capability(M, mode); !why.empty()) {
        msg << "after the failure (rank of M_tt now " << dof << ") " << why << "; the vehicle cannot keep flying";
        cannot_fly_ = true;
      } else if (VectorX uh; !hover_input(M, t_h_, plant_.u_min, plant_.u_max, uh, failed_)) {
        msg << "after the failure no input of the remaining rotors produces the hover wrench; the vehicle cannot keep "
               "flying";
        cannot_fly_ = true;
      } else {
        for (int i = 0; i < n_; ++i)
          if (failed_[static_cast<std::size_t>(i)]) uh(i) = plant_.u_min;
        auto a = factory_(M, t_h_, plant_.u_min, plant_.u_max, uh);
        ControllerGains g = tune_gains(plant_, *a, mode, opt_.motor_time_constant_s, opt_.tuning);
        ctrl_.replace_allocator(std::move(a), g);
        res_.reallocated = true;
        msg << "re-allocated over " << (n_ - static_cast<int>(res_.failed_rotors.size())) << " rotors (" << dof
            << "DOF, " << to_string(mode) << ") after the failure of rotor";
        for (int r : res_.failed_rotors) msg << ' ' << r;
      }
      res_.message = msg.str();
    }
  }

  void update_reference(double t) {
    if (t >= opt_.step_time_s) {
      if (opt_.scenario == Scenario::kStep) target_ = Vector3(0.0, 0.0, opt_.step_m);
      if (opt_.scenario == Scenario::kTranslate) target_ = Vector3(opt_.step_m, 0.0, 0.0);
      if (opt_.scenario == Scenario::kYawStep) yaw_ref_ = opt_.yaw_step_rad;
    }
    ref_.yaw = yaw_ref_;
  }

  /// Metrics on the true state at t (and a recorded sample if `log`); false once diverged.
  bool observe(double t, bool log) {
    SimMetrics& mt = res_.metrics;
    R_ = s_.q.toRotationMatrix();
    const double pos_err = (s_.x - ref_.x).norm();
    const double tilt = std::acos(std::clamp(R_(2, 2), -1.0, 1.0));
    if (!s_.x.allFinite() || !s_.v.allFinite() || !s_.omega.allFinite() || pos_err > opt_.divergence_position_m ||
        tilt > opt_.divergence_tilt_rad) {
      diverged_ = true;
      std::ostringstream msg;
      msg << "diverged at t = " << t << " s (position error " << pos_err << " m, tilt " << tilt * kRadToDeg << " deg)";
      append_message(msg.str());
      return false;
    }
    mt.max_position_error_m = std::max(mt.max_position_error_m, pos_err);
    mt.max_tilt_deg = std::max(mt.max_tilt_deg, tilt * kRadToDeg);
    const Vector3 rpy = euler_rpy(R_);
    const double yaw_err = std::remainder(rpy(2) - yaw_ref_, 2.0 * std::numbers::pi);
    mt.max_yaw_error_deg = std::max(mt.max_yaw_error_deg, std::abs(yaw_err) * kRadToDeg);
    stats_.yaw_sq += yaw_err * yaw_err;
    ++stats_.yaw_count;
    if (t >= opt_.duration_s - kFinalWindow) stats_.final_err = std::max(stats_.final_err, pos_err);
    if (t >= opt_.stats_start_fraction * opt_.duration_s) accumulate_inputs();
    if (log) record(t, rpy);
    return true;
  }

  void accumulate_inputs() {
    for (int i = 0; i < n_; ++i) {
      if (failed_[static_cast<std::size_t>(i)]) continue;
      const double ui = s_.u(i);
      stats_.sum_u += ui;
      stats_.sum_u2 += ui * ui;
      ++stats_.count_u;
      stats_.sum_rotor(i) += ui;
      stats_.count_rotor(i) += 1.0;
    }
  }

  void record(double t, const Vector3& rpy) {
    SimSample smp;
    smp.t = t;
    smp.x = s_.x;
    smp.x_ref = ref_.x;
    smp.rpy_deg = rpy * kRadToDeg;
    smp.yaw_ref_deg = yaw_ref_ * kRadToDeg;
    smp.u = s_.u;
    smp.saturated = ctrl_.last_flags().saturated;
    track_step(smp);
    if (opt_.on_sample) opt_.on_sample(smp);
    keep(std::move(smp));
  }

  /// Keeps every keep_every_-th sample; at the cap, halves the kept series (evenly spaced still).
  void keep(SimSample&& smp) {
    const long r = res_.recorded_samples++;
    last_ = smp;
    if (r % keep_every_ != 0) return;
    auto& kept = res_.samples;
    if (opt_.max_kept_samples > 0 && kept.size() >= opt_.max_kept_samples) {
      std::size_t w = 0;
      for (std::size_t i = 0; i < kept.size(); i += 2) kept[w++] = std::move(kept[i]);
      kept.resize(w);
      keep_every_ *= 2;
      if (r % keep_every_ != 0) return;
    }
    kept.push_back(std::move(smp));
  }

  /// The step-response figures of SimMetrics, sample by sample (independent of what is kept).
  void track_step(const SimSample& sm) {
    step_.t_end = sm.t;
    step_.any = true;
    const int axis = step_axis();
    if (axis < 0 || sm.t < opt_.step_time_s) return;
    const double y = (axis == 3 ? sm.rpy_deg(2) : sm.x(axis)) / step_size();  // progress toward the step
    if (std::abs(y - 1.0) > opt_.settling_band) step_.last_out = sm.t;
    if (step_.t10 < 0.0 && y >= 0.1) step_.t10 = sm.t;
    if (step_.t90 < 0.0 && y >= 0.9) step_.t90 = sm.t;
    step_.peak = std::max(step_.peak, y);
  }

  /// The axis a step scenario moves (0 x, 2 z, 3 yaw) or -1, and its size (m or deg).
  [[nodiscard]] int step_axis() const {
    if (opt_.scenario == Scenario::kStep) return 2;
    if (opt_.scenario == Scenario::kTranslate) return 0;
    if (opt_.scenario == Scenario::kYawStep) return 3;
    return -1;
  }
  [[nodiscard]] double step_size() const {
    return opt_.scenario == Scenario::kYawStep ? opt_.yaw_step_rad * kRadToDeg : opt_.step_m;
  }

  /// The controller's measurement: the true state, with seeded Gaussian noise if enabled.
  void measure() {
    meas_.x = s_.x;
    meas_.v = s_.v;
    meas_.q = s_.q;
    meas_.omega = s_.omega;
    if (!opt_.noise.enabled) return;
    auto noise3 = [&](double sd) { return Vector3(sd * N01_(rng_), sd * N01_(rng_), sd * N01_(rng_)); };
    meas_.x += noise3(opt_.noise.position_std_m);
    meas_.v += noise3(opt_.noise.velocity_std_mps);
    const Vector3 dth = noise3(opt_.noise.attitude_std_rad);
    meas_.q = (s_.q * Eigen::Quaterniond(Eigen::AngleAxisd(dth.norm(), dth.norm() > 0 ? Vector3(dth.normalized())
                                                                                    : Vector3::UnitZ())))
                  .normalized();
    meas_.omega += noise3(opt_.noise.rate_std_radps);
  }

  void control(double t) {
    measure();
    ctrl_.update(ref_, meas_, opt_.dt_s * opt_.control_decimation, u_cmd_);
    for (int i = 0; i < n_; ++i)
      if (failed_[static_cast<std::size_t>(i)]) u_cmd_(i) = plant_.u_min;
    ++stats_.control_steps;
    if (ctrl_.last_flags().saturated) ++stats_.saturated_steps;
    const double att_err = rotation_angle(ctrl_.desired_attitude(), R_) * kRadToDeg;
    SimMetrics& mt = res_.metrics;
    if (t > 0.0 || opt_.scenario != Scenario::kYawStep) mt.max_attitude_error_deg = std::max(mt.max_attitude_error_deg, att_err);
  }

  /// Reference shaping: third-order critically damped filter at the axis' position bandwidth
  /// (explicit Euler of the jerk filter, axis by axis).
  void shape_reference() {
    for (int a = 0; a < 3; ++a) {
      const double w = w_ref_(a);
      const double jerk = w * w * w * (target_(a) - ref_.x(a)) - 3.0 * w * w * ref_.v(a) - 3.0 * w * ref_.a(a);
      ref_.x(a) += opt_.dt_s * ref_.v(a);
      ref_.v(a) += opt_.dt_s * ref_.a(a);
      ref_.a(a) += opt_.dt_s * jerk;
    }
  }

  /// Step response figures from the recorded samples.
  void step_response() {
    if (step_axis() < 0 || step_size() == 0.0 || !step_.any) return;
    const double last_out = step_.last_out, t10 = step_.t10, t90 = step_.t90, peak = step_.peak;
    SimMetrics& mt = res_.metrics;
    const double t_end = step_.t_end;
    mt.settling_time_s = (last_out < t_end && !diverged_) ? std::max(0.0, last_out - opt_.step_time_s) : -1.0;
    if (last_out < 0.0) mt.settling_time_s = 0.0;
    mt.overshoot_percent = std::max(0.0, (peak - 1.0) * 100.0);
    mt.rise_time_s = (t10 >= 0.0 && t90 >= 0.0) ? t90 - t10 : -1.0;
  }

  const PlantModel& plant_;
  const SimOptions& opt_;
  const int n_;
  std::vector<SimEvent> events_;
  AllocatorFactory factory_;
  Wrench t_h_;
  SimResult& res_;
  FlightController ctrl_;
  std::unique_ptr<BodyEngine> body_;
  VectorX w_wake_, w_fail_;
  RigidBodyState s_;
  VectorX u_cmd_;
  ExternalLoads loads_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> N01_{0.0, 1.0};
  Vector3 target_ = Vector3::Zero();
  double yaw_ref_ = 0.0;
  Reference ref_;
  Vector3 w_ref_;
  std::vector<bool> failed_;
  std::size_t next_event_ = 0;
  std::vector<std::pair<double, int>> pending_realloc_;
  RunningStats stats_;
  Measurement meas_;
  Matrix3 R_ = Matrix3::Identity();  ///< attitude of the true state at the current step
  bool diverged_ = false;
  bool cannot_fly_ = false;
  long keep_every_ = 1;  ///< of the recorded samples, every keep_every_-th is kept
  SimSample last_;       ///< the latest recorded sample
  struct StepTrack {
    bool any = false;
    double t_end = 0.0, last_out = -1.0, t10 = -1.0, t90 = -1.0, peak = 0.0;
  } step_;
};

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
  if (engine == Engine::kMujoco && mujoco_model.empty())
    return "mujoco_model: the mujoco engine needs the vehicle's MJCF model (io::mjcf)";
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
  std::vector<SimEvent> events = scheduled_events(plant.rotors(), opt);
  SimResult res;
  res.scenario = opt.scenario;
  res.duration_s = opt.duration_s;
  res.engine = opt.engine;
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
  if (!hover_input(plant.M_tt, t_h, plant.u_min, plant.u_max, u_h,
                   std::vector<bool>(static_cast<std::size_t>(plant.rotors()), false))) {
    res.message = "cannot hover: no input within [u_min, u_max] produces the hover wrench";
    return res;
  }
  auto alloc = factory(plant.M_tt, t_h, plant.u_min, plant.u_max, u_h);
  res.allocator_name = alloc->name();
  res.hover_input_pinv_mean = alloc->hover_input().mean();
  res.gains = tune_gains(plant, *alloc, res.mode, opt.motor_time_constant_s, opt.tuning);
  FlightRun run(plant, opt, std::move(events), factory, t_h, std::move(alloc), res.gains, res);
  run.fly();
  run.summarise();
  return res;
}

}  // namespace dodeca::sim
