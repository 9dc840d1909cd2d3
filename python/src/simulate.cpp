// dodeca.simulate: closed-loop flight (api::simulate, as `dodeca simulate`): the summary of the
// CLI's JSON plus the recorded time series as numpy arrays, one row per sample.

#include "common.hpp"
#include "schema_arguments.hpp"
#include "dodeca/api/simulate.hpp"

namespace dodeca::python {

using Simulation = Result<api::SimulateReport>;

namespace {

/// Stacks one quantity of every recorded sample into a (k x cols) array.
template <class Get>
MatrixX stack(const Simulation& r, Eigen::Index cols, Get get) {
  const auto& s = r.report.result.samples;
  MatrixX out(static_cast<Eigen::Index>(s.size()), cols);
  for (std::size_t i = 0; i < s.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = get(s[i]).transpose();
  return out;
}

/// The summary keys of `dodeca simulate --json` offered as attributes, with their documentation.
struct SummaryKey {
  const char* key;
  const char* doc;
};
const SummaryKey kSummary[] = {
    {"name", "Configuration name."},
    {"scenario", doc::simulate__SimulateRequest__scenario},
    {"duration_s", "Simulated time (s)."},
    {"stable", "True if the flight stayed bounded and tracked its reference."},
    {"mean_motor_input", doc::simulator__SimMetrics__mean_motor_input},
    {"motor_input_std", doc::simulator__SimMetrics__motor_input_std},
    {"max_position_error_m", doc::simulator__SimMetrics__max_position_error_m},
    {"max_attitude_error_deg", doc::simulator__SimMetrics__max_attitude_error_deg},
    {"saturated_fraction", doc::simulator__SimMetrics__saturated_fraction},
    {"failed_rotors", "Rotors stopped during the flight."},
    {"dof", "DOF of the vehicle."},
    {"control_mode", "underactuated (4DOF cascade) or fully-actuated (6DOF)."},
    {"allocator", "The real-time allocator in the loop."},
    {"final_position_error_m", "Position error at the end (m)."},
    {"max_tilt_deg", "Largest tilt of the body z axis (degrees)."},
    {"max_yaw_error_deg", doc::simulator__SimMetrics__max_yaw_error_deg},
    {"yaw_rms_error_deg", "RMS yaw error (degrees)."},
    {"settling_time_s", doc::simulator__SimMetrics__settling_time_s},
    {"rise_time_s", doc::simulator__SimMetrics__rise_time_s},
    {"overshoot_percent", "Overshoot of the step (%)."},
    {"mean_input_per_rotor", "Mean input of each rotor over the statistics window."},
    {"reallocated", "True if the allocation was recomputed after a rotor failure."},
    {"message", doc::simulator__SimResult__message},
    {"dt_s", doc::simulate__SimulateRequest__dt},
    {"motor_time_constant_s", "Motor time constant (s)."},
    {"wake", "The rotor-wake model: {enabled, loss_per_overlap, effectiveness}."},
    {"gains", "The controller gains derived from the vehicle."},
};

}  // namespace

void expose_simulate(py::module_& m) {
  py::class_<Simulation> cls(m, "Simulation", doc::simulate);
  for (const SummaryKey& k : kSummary) json_attribute(cls, k.key, {k.key}, k.doc);
  cls.def_property_readonly(
         "t", [](const Simulation& r) { return VectorX(stack(r, 1, [](const sim::SimSample& s) { return Eigen::Matrix<double, 1, 1>(s.t); })); },
         "Sample times (k, s), recorded at 100 Hz.")
      .def_property_readonly(
          "position", [](const Simulation& r) { return stack(r, 3, [](const sim::SimSample& s) { return s.x; }); },
          "Position of the centre of mass (k x 3, m, inertial frame).")
      .def_property_readonly(
          "position_ref", [](const Simulation& r) { return stack(r, 3, [](const sim::SimSample& s) { return s.x_ref; }); },
          "Position reference (k x 3, m).")
      .def_property_readonly(
          "rpy_deg", [](const Simulation& r) { return stack(r, 3, [](const sim::SimSample& s) { return s.rpy_deg; }); },
          "Roll, pitch, yaw (k x 3, degrees, Z-Y-X Euler angles).")
      .def_property_readonly(
          "attitude",
          [](const Simulation& r) {
            return stack(r, 4, [](const sim::SimSample& s) { return api::attitude_quaternion(s); });
          },
          paragraphs({"Attitude quaternions (k x 4: w, x, y, z).", doc::simulate__attitude_quaternion}).c_str())
      .def_property_readonly(
          "yaw_ref_deg",
          [](const Simulation& r) {
            return VectorX(stack(r, 1, [](const sim::SimSample& s) { return Eigen::Matrix<double, 1, 1>(s.yaw_ref_deg); }));
          },
          "Yaw reference (k, degrees).")
      .def_property_readonly(
          "inputs",
          [](const Simulation& r) {
            const auto& s = r.report.result.samples;
            const Eigen::Index n = s.empty() ? 0 : s.front().u.size();
            return stack(r, n, [](const sim::SimSample& x) { return x.u; });
          },
          "Motor inputs produced (k x n).")
      .def_property_readonly(
          "saturated",
          [](const Simulation& r) {
            const auto& s = r.report.result.samples;
            Eigen::Array<bool, Eigen::Dynamic, 1> out(static_cast<Eigen::Index>(s.size()));
            for (std::size_t i = 0; i < s.size(); ++i) out(static_cast<Eigen::Index>(i)) = s[i].saturated;
            return out;
          },
          "True where the inputs were scaled or clipped (k, bool).");
  json_dict(cls, doc::simulate__to_json);
  cls.def(
      "series_json", [](const Simulation& r, int max_points) { return from_json(api::series_json(r.report, max_points)); },
      py::arg("max_points") = 2000, doc::simulate__series_json);
  cls.def("__repr__", [](const Simulation& r) {
    return "<dodeca.Simulation '" + r.report.name + "' " + r.report.request.scenario + ">";
  });

  // Every computation option from api::simulate_schema(); the files to write are this function's own.
  static const std::vector<std::string> kPositional{"scenario", "duration"};
  static const std::vector<OwnArgument> kOwn{
      {"csv", "write the time series to this CSV file (streamed during the run: every sample)"},
      {"plot", "write a fig. 18-style plot (.png or .svg)"}};
  py::options options;
  options.disable_function_signatures();  // the docstring's first line is the schema's signature
  m.def(
      "simulate",
      [](const Configuration& c, const py::args& args, const py::kwargs& kwargs) {
        api::SimulateRequest q;
        std::map<std::string, py::object> own;
        read_arguments(q, api::simulate_schema(), "simulate", kPositional, args, kwargs, kOwn, own);
        auto text = [&own](const char* name) -> std::string {
          const auto it = own.find(name);
          return it == own.end() || it->second.is_none() ? std::string() : py::str(it->second).cast<std::string>();
        };
        q.csv = text("csv");  // streamed as the run goes: every sample, whatever the length of the run
        const std::string plot = text("plot");
        api::SimulateReport r = [&] {
          py::gil_scoped_release release;
          try {
            api::SimulateReport out = api::simulate(c, q);
            api::write_flight_files(out, "", plot);
            return out;
          } catch (const InputError& e) {
            throw InputError(api::respelled(e.what(), api::FrontEnd::kPython));  // name the keyword
          }
        }();
        nlohmann::json j = api::to_json(r);
        return Simulation{std::move(r), std::move(j)};
      },
      py::arg("cfg"),
      paragraphs({schema_docstring(api::simulate_schema(), "simulate", kPositional, kOwn),
                  "A closed-loop flight of `cfg`, as `dodeca simulate`.", doc::simulate, doc::simulate__write_flight_files,
                  doc::simulate__simulate})
          .c_str());
}

}  // namespace dodeca::python
