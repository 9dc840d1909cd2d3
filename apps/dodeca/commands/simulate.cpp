// `dodeca simulate CONFIG --scenario ...`: closed-loop flight simulation (Sections II.C, VI; docs/cli.md).

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct SimulateCli {
  ConfigArgs config;
  std::string scenario = "hover";
  double duration = 0.0;
  bool duration_given = false;  ///< --duration was on the command line (else the scenario's default)
  bool wake = false;
  double wake_loss = sim::kDefaultWakeLoss;
  std::string csv, plot;
  bool json = false;
  std::string allocation = "pinv";
  std::string allocator = "matrix";
  double motor_tau = sim::kDefaultMotorTimeConstant;
  double dt = 0.001;
  std::string engine = "rk4";
  int failed_rotor = 0;
  double event_time = 1.0;
  bool noise = false;
  std::uint64_t seed = 1;
  std::vector<double> wind;
  double payload_kg = 0.0;
  double payload_time = 1.0;
};

void run(const SimulateCli& o, ExitCode* code) {
  api::refuse_input_as_output(o.config, "--csv", o.csv);
  api::refuse_input_as_output(o.config, "--plot", o.plot);
  const Configuration c = load_config_args(o.config);
  api::SimulateRequest q;
  q.scenario = o.scenario;
  if (o.duration_given) q.duration = o.duration;
  q.wake = o.wake;
  q.wake_loss = o.wake_loss;
  q.allocation = o.allocation;
  q.allocator = o.allocator;
  q.motor_tau = o.motor_tau;
  q.dt = o.dt;
  q.engine = o.engine;
  q.failed_rotor = o.failed_rotor;
  q.event_time = o.event_time;
  q.noise = o.noise;
  q.seed = o.seed;
  if (!o.wind.empty()) {
    if (o.wind.size() != 3) throw InputError("--wind: expected 3 numbers fx,fy,fz (N), got " + std::to_string(o.wind.size()));
    q.wind = Vector3(o.wind[0], o.wind[1], o.wind[2]);
  }
  q.payload_kg = o.payload_kg;
  q.payload_time = o.payload_time;
  q.csv = o.csv;  // streamed while the run goes
  q.cancel = interrupt_token();
  if (::isatty(STDERR_FILENO)) q.progress = stderr_progress("simulate", "steps");
  const api::SimulateReport rep = api::simulate(c, q);
  const sim::SimResult& r = rep.result;
  const sim::SimOptions& so = rep.options;
  api::write_flight_files(rep, "", o.plot);
  if (r.interrupted) std::cerr << "dodeca simulate: interrupted; the output is partial (" << r.message << ")\n";
  const auto& m = r.metrics;
  const auto& g = r.gains;
  if (o.json) {
    nlohmann::json j = api::to_json(rep);
    if (!o.csv.empty()) j["csv"] = o.csv;
    if (!o.plot.empty()) j["plot"] = o.plot;
    print_json(j);
  } else {
    std::cout << c.name() << ": scenario " << sim::to_string(r.scenario) << ", " << fmt(r.duration_s, 1) << " s at "
              << fmt(1.0 / so.dt_s, 0) << " Hz (" << (r.engine == sim::Engine::kMujoco ? "MuJoCo" : "RK4") << "), " << r.dof << "DOF " << sim::to_string(r.mode) << " control, "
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
  *code = r.interrupted ? ExitCode::kInterrupted : ExitCode::kOk;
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
  cmd->add_option("--engine", o->engine,
                  "flight engine: rk4 (default: dodeca's own Runge-Kutta) | mujoco (MuJoCo steps the vehicle's MJCF; "
                  "controller, allocator, motor lag, wake, wind, payload and failures stay dodeca's)");
  cmd->add_option("--failed-rotor", o->failed_rotor, "rotor that fails in the failure scenario (default 0)");
  cmd->add_option("--event-time", o->event_time, "time of the step / failure in s (default 1)");
  cmd->add_flag("--noise", o->noise, "add Gaussian sensor noise (seeded)");
  cmd->add_option("--seed", o->seed, "noise seed (default 1)")->check(non_negative_integer());
  cmd->add_option("--wind", o->wind, "constant wind force fx,fy,fz in N (inertial frame)")->delimiter(',');
  cmd->add_option("--payload", o->payload_kg, "payload mass in kg added at --payload-time (default none)");
  cmd->add_option("--payload-time", o->payload_time, "time of the payload change in s (default 1)");
  cmd->add_option("--csv", o->csv, "write the time series (100 Hz) to this CSV file");
  cmd->add_option("--plot", o->plot, "write a fig. 18-style plot (.png or .svg)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code, cmd] {
    o->duration_given = cmd->count("--duration") > 0;
    run(*o, code);
  });
}

DODECA_REGISTER_COMMAND("simulate", setup);

}  // namespace
}  // namespace dodeca::cli
