// `dodeca simulate CONFIG --scenario ...`: closed-loop flight simulation (Sections II.C, VI; docs/cli.md).

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/sim/allocation_bridge.hpp"
#include "dodeca/sim/plots.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct SimulateCli {
  ConfigArgs config;
  std::string scenario = "hover";
  double duration = -1.0;
  bool wake = false;
  double wake_loss = sim::kDefaultWakeLoss;
  std::string csv, plot;
  bool json = false;
  std::string allocation = "pinv";
  std::string allocator = "matrix";
  double motor_tau = sim::kDefaultMotorTimeConstant;
  double dt = 0.001;
  int failed_rotor = 0;
  double event_time = 1.0;
  bool noise = false;
  std::uint64_t seed = 1;
  std::vector<double> wind;
  double payload_kg = 0.0;
  double payload_time = 1.0;
};

/// Default durations: hover long enough for Table II-like statistics, manoeuvres to settle.
constexpr double kDefaultHoverDuration = 30.0;
constexpr double kDefaultManoeuvreDuration = 20.0;

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json vec(const Vector3& v) { return {num(v(0)), num(v(1)), num(v(2))}; }

void run(const SimulateCli& o, ExitCode* code) {
  const Configuration c = load_config_args(o.config);
  sim::SimOptions so;
  so.scenario = sim::scenario_from_string(o.scenario);
  so.duration_s = o.duration > 0.0 ? o.duration
                                   : (so.scenario == sim::Scenario::kHover ? kDefaultHoverDuration
                                                                           : kDefaultManoeuvreDuration);
  if (!(o.duration > 0.0) && o.duration != -1.0)
    throw InputError("--duration: must be > 0 seconds, got " + std::to_string(o.duration));
  so.dt_s = o.dt;
  so.motor_time_constant_s = o.motor_tau;
  so.wake.enabled = o.wake;
  so.wake.loss_per_overlap = o.wake_loss;
  so.failed_rotor = o.failed_rotor;
  so.step_time_s = o.event_time;
  so.noise.enabled = o.noise;
  so.noise.seed = o.seed;
  if (!o.wind.empty()) {
    if (o.wind.size() != 3) throw InputError("--wind: expected 3 numbers fx,fy,fz (N), got " + std::to_string(o.wind.size()));
    so.disturbance.force_I = Vector3(o.wind[0], o.wind[1], o.wind[2]);
  }
  if (o.payload_kg != 0.0) so.events.push_back({sim::SimEvent::Kind::kPayloadChange, o.payload_time, 0, o.payload_kg});
  if (so.scenario == sim::Scenario::kFailure && (o.failed_rotor < 0 || o.failed_rotor >= c.size()))
    throw InputError("--failed-rotor: must be in [0, " + std::to_string(c.size() - 1) + "], got " +
                     std::to_string(o.failed_rotor));
  so.allocator_factory = sim::realtime_allocator_factory(sim::realtime_allocator_from_string(o.allocator),
                                                         sim::method_allocator_factory(c, allocation::method_from_string(o.allocation)));
  const sim::PlantModel plant = sim::plant_from_configuration(c);
  const sim::SimResult r = sim::simulate(plant, so);
  if (r.samples.empty()) throw InfeasibleError("simulate " + c.name() + ": " + r.message);
  if (!o.csv.empty()) sim::write_flight_csv(r, o.csv);
  if (!o.plot.empty()) {
    sim::PlotOptions po;
    po.title = c.name() + ": " + sim::to_string(r.scenario);
    sim::write_flight_plot(r, o.plot, po);
  }
  const auto& m = r.metrics;
  const auto& g = r.gains;
  if (o.json) {
    nlohmann::json failed = nlohmann::json::array();
    for (int f : r.failed_rotors) failed.push_back(f);
    nlohmann::json j = {
        {"name", c.name()},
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
        {"final_position_error_m", num(m.final_position_error_m)},
        {"max_tilt_deg", num(m.max_tilt_deg)},
        {"max_yaw_error_deg", num(m.max_yaw_error_deg)},
        {"yaw_rms_error_deg", num(m.yaw_rms_error_deg)},
        {"settling_time_s", m.settling_time_s >= 0.0 ? num(m.settling_time_s) : nlohmann::json(nullptr)},
        {"rise_time_s", m.rise_time_s >= 0.0 ? num(m.rise_time_s) : nlohmann::json(nullptr)},
        {"overshoot_percent", num(m.overshoot_percent)},
        {"mean_input_per_rotor", to_json_vector(m.mean_input_per_rotor)},
        {"reallocated", r.reallocated},
        {"message", r.message},
        {"dt_s", so.dt_s},
        {"motor_time_constant_s", so.motor_time_constant_s},
        {"wake", {{"enabled", r.wake_enabled},
                  {"loss_per_overlap", so.wake.loss_per_overlap},
                  {"effectiveness", to_json_vector(r.wake_effectiveness)}}},
        {"gains", {{"k_att", vec(g.k_att)}, {"k_rate", vec(g.k_rate)}, {"ki_rate", vec(g.ki_rate)},
                   {"kp_pos", vec(g.kp_pos)}, {"kd_pos", vec(g.kd_pos)}, {"ki_pos", vec(g.ki_pos)},
                   {"rate_bandwidth", vec(g.rate_bandwidth)}, {"position_bandwidth", vec(g.position_bandwidth)},
                   {"torque_authority_nm", vec(g.torque_authority)},
                   {"torque_limited", {g.torque_limited[0], g.torque_limited[1], g.torque_limited[2]}}}},
    };
    if (!o.csv.empty()) j["csv"] = o.csv;
    if (!o.plot.empty()) j["plot"] = o.plot;
    print_json(j);
  } else {
    std::cout << c.name() << ": scenario " << sim::to_string(r.scenario) << ", " << fmt(r.duration_s, 1) << " s at "
              << fmt(1.0 / so.dt_s, 0) << " Hz (RK4), " << r.dof << "DOF " << sim::to_string(r.mode) << " control, "
              << r.allocator_name << " allocation, motor lag " << so.motor_time_constant_s << " s\n";
    if (r.wake_enabled)
      std::cout << "rotor-wake thrust-loss model ON (loss " << so.wake.loss_per_overlap
                << " of thrust per fully overlapped disc; minimum rotor effectiveness "
                << fmt(r.wake_effectiveness.minCoeff(), 3) << ")\n";
    Table t({"quantity", "value"});
    t.add_row({"stable", m.stable ? "yes" : "no"});
    t.add_row({"mean motor input", fmt(m.mean_motor_input, 4)});
    t.add_row({"motor input std", fmt(m.motor_input_std, 4)});
    t.add_row({"max position error (m)", fmt(m.max_position_error_m, 4)});
    t.add_row({"max attitude error (deg)", fmt(m.max_attitude_error_deg, 3)});
    t.add_row({"max tilt (deg)", fmt(m.max_tilt_deg, 3)});
    t.add_row({"max yaw error (deg)", fmt(m.max_yaw_error_deg, 3)});
    t.add_row({"saturated fraction", fmt(m.saturated_fraction, 4)});
    if (m.settling_time_s >= 0.0) t.add_row({"settling time (s)", fmt(m.settling_time_s, 2)});
    if (m.rise_time_s >= 0.0) t.add_row({"rise time 10-90% (s)", fmt(m.rise_time_s, 2)});
    if (so.scenario == sim::Scenario::kStep || so.scenario == sim::Scenario::kTranslate ||
        so.scenario == sim::Scenario::kYawStep)
      t.add_row({"overshoot (%)", fmt(m.overshoot_percent, 2)});
    std::string fr;
    for (int f : r.failed_rotors) fr += (fr.empty() ? "" : " ") + std::to_string(f);
    t.add_row({"failed rotors", fr.empty() ? "none" : fr});
    std::cout << t.str();
    std::cout << "gains: k_att " << fmt(g.k_att(0), 3) << "/" << fmt(g.k_att(1), 3) << "/" << fmt(g.k_att(2), 3)
              << " 1/s, rate bandwidth " << fmt(g.rate_bandwidth(0), 2) << "/" << fmt(g.rate_bandwidth(1), 2) << "/"
              << fmt(g.rate_bandwidth(2), 2) << " rad/s, position bandwidth " << fmt(g.position_bandwidth(0), 2)
              << "/" << fmt(g.position_bandwidth(1), 2) << "/" << fmt(g.position_bandwidth(2), 2) << " rad/s\n";
    if (!r.message.empty()) std::cout << "note: " << r.message << "\n";
    if (!o.csv.empty()) std::cout << "time series written to " << o.csv << "\n";
    if (!o.plot.empty()) std::cout << "plot written to " << o.plot << "\n";
  }
  *code = ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<SimulateCli>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Closed-loop flight simulation (eqs. 7-9, RK4 at 1 kHz, first-order motor lag, inputs saturated to "
      "[u_min, u_max]) with a cascade position -> attitude -> rate PID controller (4DOF) or a fully actuated "
      "controller (6DOF: force and torque independent), all gains derived automatically from mass, inertia, "
      "motor lag and the allocation's authority. Scenarios: hover (Table II: mean motor input over the second "
      "half), step (+1 m in z at t = 1 s), yaw-step (+30 deg), translate (+1 m in x), failure (rotor "
      "--failed-rotor stops at t = 1 s; re-allocation after 0.05 s). Reports stability, motor input mean/std, "
      "tracking errors, saturation and settling figures.");
  add_config_args(cmd, o->config);
  cmd->add_option("--scenario", o->scenario, "hover | step | yaw-step | translate | failure (default hover)");
  cmd->add_option("--duration", o->duration, "simulated time in s (default 30 for hover, 20 otherwise)");
  cmd->add_flag("--wake", o->wake, "enable the rotor-wake thrust-loss model (off by default; stated in the output)");
  cmd->add_option("--wake-loss", o->wake_loss, "thrust loss of a fully overlapped rotor (default 0.42, calibrated to Section VI.C)");
  cmd->add_option("--allocation", o->allocation, "pinv (default) | sphere | ellipse | power (allocation library)");
  cmd->add_option("--allocator", o->allocator,
                  "real-time allocator in the loop: matrix (default: thrust-priority a-posteriori scaling) | "
                  "sequential (prioritised axis groups) | wls (box-constrained weighted least squares)");
  cmd->add_option("--motor-tau", o->motor_tau, "motor time constant in s (default 0.05)");
  cmd->add_option("--dt", o->dt, "integration step in s (default 0.001 = 1 kHz)");
  cmd->add_option("--failed-rotor", o->failed_rotor, "rotor that fails in the failure scenario (default 0)");
  cmd->add_option("--event-time", o->event_time, "time of the step / failure in s (default 1)");
  cmd->add_flag("--noise", o->noise, "add Gaussian sensor noise (seeded)");
  cmd->add_option("--seed", o->seed, "noise seed (default 1)");
  cmd->add_option("--wind", o->wind, "constant wind force fx,fy,fz in N (inertial frame)")->delimiter(',');
  cmd->add_option("--payload", o->payload_kg, "payload mass in kg added at --payload-time (default none)");
  cmd->add_option("--payload-time", o->payload_time, "time of the payload change in s (default 1)");
  cmd->add_option("--csv", o->csv, "write the time series (100 Hz) to this CSV file");
  cmd->add_option("--plot", o->plot, "write a fig. 18-style plot (.png or .svg)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("simulate", setup);

}  // namespace
}  // namespace dodeca::cli
