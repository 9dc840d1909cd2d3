// Report section "Flight" (order 60): Table II analogue (hover motor input, wake model off/on,
// beside the paper's values) and fig. 18-style plots for the quadrotor and the tetra-quad,
// including the yaw step that shows the tetra-quad's weak yaw (eq. 45, Section VI.B).

#include <cmath>
#include <filesystem>
#include <map>
#include <ostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/render/flight_plots.hpp"
#include "dodeca/sim/flight_csv.hpp"
#include "dodeca/sim/simulator.hpp"

namespace dodeca::cli {
namespace {

/// Hover durations (s): the paper hovered "at least 30 s"; quick mode for tests.
constexpr double kHoverDuration = 30.0;
constexpr double kQuickHoverDuration = 8.0;
constexpr double kYawDuration = 15.0;
constexpr double kQuickYawDuration = 12.0;
constexpr double kManoeuvreDuration = 20.0;
constexpr double kQuickManoeuvreDuration = 20.0;  // 4DOF translations settle in ~15 s

/// Table II of the paper: average control input during hover.
const std::map<std::string, double>& paper_table2() {
  static const std::map<std::string, double> t{{"quadrotor", 0.30},  {"hexarotor", 0.31},  {"hexarotor-6dof", 0.58},
                                               {"tetra-quad", 0.34}, {"tetra-deca", 0.35}, {"tetra-hexadeca", 0.37}};
  return t;
}

std::string esc(const std::string& s) { return html_escape(s); }

std::string num(double v, int digits) { return std::isfinite(v) ? fmt(v, digits) : "&ndash;"; }

void write_flight(const ReportContext& ctx, std::ostream& html) {
  const double hover_s = ctx.quick ? kQuickHoverDuration : kHoverDuration;
  const double yaw_s = ctx.quick ? kQuickYawDuration : kYawDuration;
  std::vector<std::string> names;
  for (const auto& b : builtin_list()) names.push_back(b.name);
  for (const auto& c : ctx.configs)
    if (!is_builtin(c)) names.push_back(c);

  html << "<p>Closed-loop simulation of eqs. (7)&ndash;(9) (RK4 at 1&nbsp;kHz, first-order motor lag "
       << sim::kDefaultMotorTimeConstant << "&nbsp;s, inputs saturated to [u_min, u_max]) with a cascade "
       << "position&rarr;attitude&rarr;rate controller whose gains are derived from each vehicle's mass, inertia, "
       << "motor lag and the authority of its pseudo-inverse allocation &mdash; the same rules for every "
       << "configuration, no hand tuning (Section VI.B names manual tuning as particularly time-consuming). "
       << "6DOF vehicles are flown fully actuated (level attitude). Hover statistics are averaged over the second "
       << "half of a " << hover_s << "&nbsp;s hover.</p>\n";
  html << "<p>The rotor-wake model is off by default; with it on, a rotor whose disc overlaps the downstream wake of "
       << "another loses " << sim::kDefaultWakeLoss << " of its thrust per fully overlapped disc (calibrated so the "
       << "three tetrahedra need on average 14&nbsp;% more hover input, Section VI.C). The controller does not know "
       << "the loss; its integral action finds the extra input.</p>\n";

  html << "<h3>Table II analogue: mean normalised motor input during hover</h3>\n<table>\n"
       << "<tr><th>configuration</th><th>modules</th><th>DOF</th><th>layers</th><th>wake off</th><th>wake on</th>"
       << "<th>increase</th><th>paper (Table II)</th><th>stable (off/on)</th></tr>\n";
  for (const auto& name : names) {
    const Configuration c = load_config(name);
    const sim::PlantModel plant = sim::plant_from_configuration(c);
    sim::SimOptions o;
    o.duration_s = hover_s;
    const sim::SimResult off = sim::simulate(plant, o);
    o.wake.enabled = true;
    const sim::SimResult on = sim::simulate(plant, o);
    const auto it = paper_table2().find(name);
    const double inc = off.metrics.mean_motor_input > 0 ? on.metrics.mean_motor_input / off.metrics.mean_motor_input - 1.0
                                                         : NAN;
    html << "<tr><td>" << esc(name) << "</td><td>" << c.size() << "</td><td>" << off.dof << "</td><td>"
         << c.num_layers() << "</td><td>" << num(off.metrics.mean_motor_input, 3) << "</td><td>"
         << num(on.metrics.mean_motor_input, 3) << "</td><td>" << (std::isfinite(inc) ? fmt(100.0 * inc, 1) + "&nbsp;%" : "&ndash;")
         << "</td><td>" << (it != paper_table2().end() ? fmt(it->second, 2) : "&ndash;") << "</td><td>"
         << (off.metrics.stable ? "yes" : "no") << "/" << (on.metrics.stable ? "yes" : "no") << "</td></tr>\n";
  }
  html << "</table>\n<p>One-layer vehicles have no overlap, so their input is m g / (n k_th) with or without the "
       << "model; the 6DOF hexarotor's tilted rotors cost thrust (0.58 in flight). The tetrahedra need more input "
       << "with the wake model, as measured.</p>\n";

  html << "<h3>Nominal manoeuvres with the automatic gains</h3>\n<table>\n"
       << "<tr><th>configuration</th><th>mode</th><th>z step 1&nbsp;m: settling (s) / overshoot</th>"
       << "<th>x translation 1&nbsp;m: settling (s) / max attitude error (&deg;) / max tilt (&deg;)</th>"
       << "<th>30&deg; yaw step: rise (s)</th><th>saturated fraction (step, translate)</th>"
       << "<th>rotor 0 failure</th></tr>\n";
  for (const auto& name : names) {
    const sim::PlantModel plant = sim::plant_from_configuration(load_config(name));
    auto run = [&](sim::Scenario sc, double d) {
      sim::SimOptions o;
      o.scenario = sc;
      o.duration_s = d;
      return sim::simulate(plant, o);
    };
    const double d = ctx.quick ? kQuickManoeuvreDuration : kManoeuvreDuration;
    const sim::SimResult st = run(sim::Scenario::kStep, d), tr = run(sim::Scenario::kTranslate, d),
                         yw = run(sim::Scenario::kYawStep, d), fl = run(sim::Scenario::kFailure, d);
    auto settle = [](const sim::SimMetrics& m) { return m.settling_time_s >= 0 ? num(m.settling_time_s, 2) : "&ndash;"; };
    html << "<tr><td>" << esc(name) << "</td><td>" << sim::to_string(st.mode) << "</td><td>" << settle(st.metrics)
         << " / " << num(st.metrics.overshoot_percent, 1) << "&nbsp;%</td><td>" << settle(tr.metrics) << " / "
         << num(tr.metrics.max_attitude_error_deg, 2) << " / " << num(tr.metrics.max_tilt_deg, 2) << "</td><td>"
         << (yw.metrics.rise_time_s >= 0 ? num(yw.metrics.rise_time_s, 2) : "&ndash;") << "</td><td>"
         << num(st.metrics.saturated_fraction, 3) << ", " << num(tr.metrics.saturated_fraction, 3) << "</td><td>"
         << (fl.metrics.stable ? "survives (re-allocated)" : "lost: " + esc(fl.message)) << "</td></tr>\n";
  }
  html << "</table>\n";

  html << "<h3>Fig. 18 analogue: motor inputs and attitude</h3>\n";
  html << "<table><tr><th>configuration</th><th>yaw torque authority (N m)</th><th>yaw rate-loop bandwidth "
          "(rad/s)</th><th>30&deg; yaw step: rise 10&ndash;90&nbsp;% (s)</th><th>settling 5&nbsp;% (s)</th>"
          "<th>saturated fraction</th></tr>\n";
  std::vector<std::string> figures;
  for (const char* name : {"quadrotor", "tetra-quad"}) {
    const sim::PlantModel plant = sim::plant_from_configuration(builtin(name));
    sim::SimOptions o;
    o.duration_s = hover_s;
    o.noise.enabled = true;
    o.wake.enabled = true;
    const sim::SimResult hover = sim::simulate(plant, o);
    dodeca::render::FlightPlotOptions po;
    po.title = std::string(name) + ": hover with sensor noise";
    const std::string hover_png = std::string("flight_hover_") + name + ".png";
    dodeca::render::write_flight_plot(hover, (ctx.out_dir / hover_png).string(), po);
    sim::SimOptions y;
    y.scenario = sim::Scenario::kYawStep;
    y.duration_s = yaw_s;
    const sim::SimResult yaw = sim::simulate(plant, y);
    po.title = std::string(name) + ": 30 deg yaw step at t = 1 s";
    const std::string yaw_png = std::string("flight_yaw_") + name + ".png";
    dodeca::render::write_flight_plot(yaw, (ctx.out_dir / yaw_png).string(), po);
    html << "<tr><td>" << name << "</td><td>" << num(yaw.gains.torque_authority(2), 3) << "</td><td>"
         << num(yaw.gains.rate_bandwidth(2), 2) << "</td><td>"
         << (yaw.metrics.rise_time_s >= 0 ? num(yaw.metrics.rise_time_s, 2) : "&ndash;") << "</td><td>"
         << (yaw.metrics.settling_time_s >= 0 ? num(yaw.metrics.settling_time_s, 2) : "&ndash;") << "</td><td>"
         << num(yaw.metrics.saturated_fraction, 3) << "</td></tr>\n";
    figures.push_back(hover_png);
    figures.push_back(yaw_png);
  }
  html << "</table>\n";
  for (const auto& f : figures) html << "<p><img src=\"" << f << "\" alt=\"" << f << "\" width=\"720\"></p>\n";
  html << "<p>In the tetra-quad the top motor carries three times the yaw coefficient of the others (eq. 45), so its "
       << "yaw torque authority is a fraction of the quadrotor's; the automatic tuning lowers the yaw bandwidth to "
       << "fit it, and the yaw step is visibly slower, with the top motor's input swinging most.</p>\n";
}

DODECA_REGISTER_REPORT_SECTION(60, "Flight: simulation, automatic gains, Table II and Fig. 18", write_flight);

}  // namespace
}  // namespace dodeca::cli
