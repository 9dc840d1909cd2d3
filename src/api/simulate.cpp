#include "dodeca/api/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "dodeca/allocation/allocate.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/api/limits.hpp"
#include "dodeca/io/mjcf.hpp"
#include "dodeca/sim/allocation_bridge.hpp"
#include "dodeca/render/flight_plots.hpp"
#include "dodeca/sim/flight_csv.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

/// Every numeric option in its range (limits.hpp), and the step count duration / dt bounded
/// before the run starts.
void check_request(const SimulateRequest& q) {
  if (q.duration) check(limits::kDuration, *q.duration);
  check(limits::kDt, q.dt);
  check(limits::kWakeLoss, q.wake_loss);
  check(limits::kMotorTau, q.motor_tau);
  check(limits::kEventTime, q.event_time);
  check(limits::kPayload, q.payload_kg);
  check(limits::kPayloadTime, q.payload_time);
  check(limits::kFailedRotor, q.failed_rotor);
  if (q.wind)
    for (int k = 0; k < 3; ++k) check(limits::kWind, (*q.wind)(k));
  const double duration = q.duration ? *q.duration : kDefaultHoverDuration;
  if (duration / q.dt > limits::kMaxSimulateSteps)
    throw InputError("--duration: " + plain(duration) + " s at --dt " + plain(q.dt) + " s is " +
                     plain(duration / q.dt) + " steps, more than the maximum " + plain(limits::kMaxSimulateSteps) +
                     " (shorten --duration or raise --dt)");
}

}  // namespace

std::string engine_model(const Configuration& c, sim::Engine engine, double timestep_s) {
  if (engine != sim::Engine::kMujoco) return {};
  io::MjcfOptions mo;
  mo.modules_as_bodies = false;
  mo.timestep_s = timestep_s;
  return io::mjcf(c, io::export_hover_input(c), mo);
}

FieldInfo engine_field() {
  return {"engine", "", "what integrates the rigid body: rk4 (dodeca's own) or mujoco (MuJoCo steps the vehicle's MJCF)",
          {}, sim::engine_names(), {}, ""};
}

FieldInfo motor_tau_field() {
  return {"motor_tau", "s", "motor time constant (first-order lag)", limits::kMotorTau, {}, {}, ""};
}

FieldInfo wake_field() { return {"wake", "", "the rotor-wake thrust-loss model", {}, {}, {}, ""}; }

FieldInfo wake_loss_field() {
  return {"wake_loss", "", "thrust loss of a fully overlapped rotor (calibrated to Section VI.C)", limits::kWakeLoss,
          {}, {}, ""};
}

const Schema<SimulateRequest>& simulate_schema() {
  using R = SimulateRequest;
  static const Schema<R> kSchema{
      "simulate",
      {
          {{"scenario", "", "hover (Table II), step (+1 m in z), yaw-step (+30 deg), translate (+1 m in x), failure (a rotor stops)",
            {}, {"hover", "step", "yaw-step", "translate", "failure"}, {}, ""},
           &R::scenario},
          {{"duration", "s", "simulated time", limits::kDuration, {}, {}, "30 s for hover, 20 s otherwise"}, &R::duration},
          {wake_field(), &R::wake},
          {wake_loss_field(), &R::wake_loss},
          {{"allocation", "", "the allocation matrix C, from the allocation library", {}, {"pinv", "sphere", "ellipse", "power"}, {}, ""},
           &R::allocation},
          {{"allocator", "", "the real-time allocator in the loop: matrix (thrust-priority scaling), sequential or wls",
            {}, {"matrix", "sequential", "wls"}, {}, ""},
           &R::allocator},
          {engine_field(), &R::engine},
          {motor_tau_field(), &R::motor_tau},
          {{"dt", "s", "integration step", limits::kDt, {}, {}, ""}, &R::dt},
          {{"failed_rotor", "", "the rotor that stops in the failure scenario", limits::kFailedRotor, {}, {}, ""},
           &R::failed_rotor},
          {{"event_time", "s", "time of the step or the failure", limits::kEventTime, {}, {}, ""}, &R::event_time},
          {{"noise", "", "seeded Gaussian sensor noise", {}, {}, {}, ""}, &R::noise},
          {{"seed", "", "seed of the sensor noise", {}, {}, {}, ""}, &R::seed},
          {{"wind", "N, inertial frame", "constant wind force fx, fy, fz", limits::kWind, {}, {}, ""}, &R::wind},
          {{"payload_kg", "kg", "payload added at the centre of mass at payload_time (negative: dropped)", limits::kPayload,
            {}, {"payload"}, ""},
           &R::payload_kg},
          {{"payload_time", "s", "time of the payload change", limits::kPayloadTime, {}, {}, ""}, &R::payload_time},
      },
      {}};
  return kSchema;
}

SimulateReport simulate(const Configuration& c, const SimulateRequest& q) {
  sim::SimOptions so;
  so.scenario = sim::scenario_from_string(q.scenario);
  check_request(q);
  so.duration_s = q.duration ? *q.duration
                             : (so.scenario == sim::Scenario::kHover ? kDefaultHoverDuration : kDefaultManoeuvreDuration);
  so.dt_s = q.dt;
  so.engine = sim::engine_from_string(q.engine);
  so.mujoco_model = engine_model(c, so.engine, q.dt);
  so.motor_time_constant_s = q.motor_tau;
  so.wake.enabled = q.wake;
  so.wake.loss_per_overlap = q.wake_loss;
  so.failed_rotor = q.failed_rotor;
  so.step_time_s = q.event_time;
  so.noise.enabled = q.noise;
  so.noise.seed = q.seed;
  if (q.wind) so.disturbance.force_I = *q.wind;
  if (q.payload_kg != 0.0) so.events.push_back({sim::SimEvent::Kind::kPayloadChange, q.payload_time, 0, q.payload_kg});
  if (so.scenario == sim::Scenario::kFailure && (q.failed_rotor < 0 || q.failed_rotor >= c.size()))
    throw InputError("--failed-rotor: must be in [0, " + std::to_string(c.size() - 1) + "], got " +
                     std::to_string(q.failed_rotor));
  so.allocator_factory = sim::realtime_allocator_factory(
      sim::realtime_allocator_from_string(q.allocator),
      sim::method_allocator_factory(c, allocation::method_from_string(q.allocation)));
  so.max_kept_samples = q.max_kept_samples;
  so.cancel = q.cancel;
  so.progress = q.progress;
  // The CSV streams during the run (opened first: a bad path fails before a long run starts).
  std::optional<sim::FlightCsvWriter> csv;
  if (!q.csv.empty()) {
    csv.emplace(q.csv);
    so.on_sample = [&csv](const sim::SimSample& s) { csv->add(s); };
  }
  SimulateReport out{c.name(), q, so, sim::simulate(sim::plant_from_configuration(c), so)};
  out.options.on_sample = nullptr;  // it refers to this frame
  if (out.result.samples.empty()) throw InfeasibleError("simulate " + c.name() + ": " + out.result.message);
  if (csv) csv->commit();
  return out;
}

nlohmann::json to_json(const SimulateReport& rep) {
  const auto& r = rep.result;
  const auto& m = r.metrics;
  const auto& g = r.gains;
  nlohmann::json failed = nlohmann::json::array();
  for (int f : r.failed_rotors) failed.push_back(f);
  return {
      {"name", rep.name},
      {"scenario", sim::to_string(r.scenario)},
      {"duration_s", r.duration_s},
      {"stable", m.stable},
      {"mean_motor_input", num(m.mean_motor_input)},
      {"motor_input_std", num(m.motor_input_std)},
      {"max_position_error_m", num(m.max_position_error_m)},
      {"max_attitude_error_deg", num(m.max_attitude_error_deg)},
      {"saturated_fraction", num(m.saturated_fraction)},
      {"failed_rotors", failed},
      {"dof", r.dof},
      {"control_mode", sim::to_string(r.mode)},
      {"allocator", r.allocator_name},
      {"engine", sim::to_string(r.engine)},
      {"final_position_error_m", num(m.final_position_error_m)},
      {"max_tilt_deg", num(m.max_tilt_deg)},
      {"max_yaw_error_deg", num(m.max_yaw_error_deg)},
      {"yaw_rms_error_deg", num(m.yaw_rms_error_deg)},
      {"settling_time_s", m.settling_time_s >= 0.0 ? num(m.settling_time_s) : nlohmann::json(nullptr)},
      {"rise_time_s", m.rise_time_s >= 0.0 ? num(m.rise_time_s) : nlohmann::json(nullptr)},
      {"overshoot_percent", num(m.overshoot_percent)},
      {"mean_input_per_rotor", vector_json(m.mean_input_per_rotor)},
      {"reallocated", r.reallocated},
      {"message", r.message},
      {"interrupted", r.interrupted},
      {"samples_recorded", r.recorded_samples},
      {"dt_s", rep.options.dt_s},
      {"motor_time_constant_s", rep.options.motor_time_constant_s},
      {"wake", {{"enabled", r.wake_enabled},
                {"loss_per_overlap", rep.options.wake.loss_per_overlap},
                {"effectiveness", vector_json(r.wake_effectiveness)}}},
      {"gains", {{"k_att", vector3_json(g.k_att)}, {"k_rate", vector3_json(g.k_rate)},
                 {"ki_rate", vector3_json(g.ki_rate)}, {"kp_pos", vector3_json(g.kp_pos)},
                 {"kd_pos", vector3_json(g.kd_pos)}, {"ki_pos", vector3_json(g.ki_pos)},
                 {"rate_bandwidth", vector3_json(g.rate_bandwidth)},
                 {"position_bandwidth", vector3_json(g.position_bandwidth)},
                 {"torque_authority_nm", vector3_json(g.torque_authority)},
                 {"torque_limited", {g.torque_limited[0], g.torque_limited[1], g.torque_limited[2]}}}},
  };
}

nlohmann::json series_json(const SimulateReport& rep, int max_points) {
  const auto& s = rep.result.samples;
  nlohmann::json t = nlohmann::json::array(), x = t, xr = t, rpy = t, yr = t, u = t, sat = t;
  if (!s.empty() && max_points >= 2) {
    const std::size_t n = s.size();
    const std::size_t k = std::min<std::size_t>(n, static_cast<std::size_t>(max_points));
    for (std::size_t i = 0; i < k; ++i) {
      // Evenly spaced indices from the first to the last sample.
      const auto& p = s[k == 1 ? 0 : (i * (n - 1)) / (k - 1)];
      t.push_back(p.t);
      x.push_back(vector3_json(p.x));
      xr.push_back(vector3_json(p.x_ref));
      rpy.push_back(vector3_json(p.rpy_deg));
      yr.push_back(num(p.yaw_ref_deg));
      u.push_back(vector_json(p.u));
      sat.push_back(p.saturated);
    }
  }
  return {{"t", t}, {"position", x}, {"position_ref", xr}, {"rpy_deg", rpy}, {"yaw_ref_deg", yr}, {"inputs", u},
          {"saturated", sat}};
}

void write_flight_files(const SimulateReport& r, const std::string& csv, const std::string& plot) {
  if (!csv.empty()) sim::write_flight_csv(r.result, csv);
  if (!plot.empty()) {
    render::FlightPlotOptions po;
    po.title = r.name + ": " + sim::to_string(r.result.scenario);
    render::write_flight_plot(r.result, plot, po);
  }
}

Eigen::Vector4d attitude_quaternion(const sim::SimSample& s) {
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(s.rpy_deg.z() * kDegToRad, Vector3::UnitZ()) *
                               Eigen::AngleAxisd(s.rpy_deg.y() * kDegToRad, Vector3::UnitY()) *
                               Eigen::AngleAxisd(s.rpy_deg.x() * kDegToRad, Vector3::UnitX());
  return {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace dodeca::api
