// `dodeca simulate CONFIG --scenario ...`: closed-loop flight simulation (Sections II.C, VI; docs/cli.md).

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include "cli_common.hpp"
#include "schema_options.hpp"
#include "command_registry.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct SimulateCli {
  ConfigArgs config;
  SchemaOptions<api::SimulateRequest> options;  ///< every computation option (api::simulate_schema)
  std::string csv, plot;
  bool json = false;
};

void run(const SimulateCli& o, ExitCode* code) {
  api::refuse_input_as_output(o.config, "--csv", o.csv);
  api::refuse_input_as_output(o.config, "--plot", o.plot);
  const Configuration c = load_config_args(o.config);
  api::SimulateRequest q;
  o.options.apply(q);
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
  o->options.add(cmd, api::simulate_schema());
  cmd->add_option("--csv", o->csv, "write the time series (100 Hz) to this CSV file");
  cmd->add_option("--plot", o->plot, "write a fig. 18-style plot (.png or .svg)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("simulate", setup);

}  // namespace
}  // namespace dodeca::cli
