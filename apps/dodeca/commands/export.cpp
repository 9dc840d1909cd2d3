// `dodeca export CONFIG --format F -o FILE`: flight-stack and tool exports (docs/cli.md).

#include <fstream>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/allocation/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/exports.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct ExportCli {
  ConfigArgs config;
  std::string format;
  std::string output;
  std::string allocation = "pinv";
  bool json = false;
};

/// The allocation matrix for the ArduPilot factors: pinv, or a method of the allocation library.
AllocationMatrix allocation_for(const Configuration& c, const std::string& method_name) {
  const allocation::Method method = allocation::method_from_string(method_name);
  if (method == allocation::Method::kPinv) return allocation::pseudo_inverse(actuation_matrix(c));
  allocation::AllocateOptions ao;
  ao.method = method;
  const allocation::AllocationSummary s = allocation::allocate(allocation::prepare(allocation::make_problem(c)), ao);
  if (s.result.status == SolveStatus::kInfeasible)
    throw InfeasibleError("export --allocation " + method_name + ": the program is infeasible (" +
                          s.result.solver_status + ")");
  if (s.result.status == SolveStatus::kLimit || s.result.status == SolveStatus::kFailure)
    throw SolverError("export --allocation " + method_name + ": " + s.result.solver + " status " +
                      s.result.solver_status);
  return s.result.C;
}

void run(const ExportCli& o, ExitCode* code) {
  if (o.output.empty()) throw InputError("-o: an output file is required");
  const Configuration c = load_config_args(o.config);
  const ActuationMatrix M = actuation_matrix(c);
  const int dof = degrees_of_freedom(M);
  std::string text, validation;
  std::vector<std::string> warnings;
  if (o.format == "ardupilot-lua") {
    text = io::ardupilot_lua(c, allocation_for(c, o.allocation), dof, o.allocation);
    validation = "FRAME_CLASS " + std::string(dof >= 6 ? "16 (Motors_6DoF)" : "15 (MotorsMatrix)");
  } else if (o.format == "px4-params") {
    text = io::px4_params(c, &warnings);
    validation = "CA_ROTOR_COUNT " + std::to_string(c.size());
  } else if (o.format == "urdf") {
    text = io::urdf(c);
    const io::UrdfSummary s = io::parse_urdf(text);
    validation = "parsed by liburdfdom: " + std::to_string(s.links) + " links, " + std::to_string(s.joints) + " joints";
  } else if (o.format == "gltf") {
    text = io::gltf(c);
    const io::GltfSummary s = io::parse_gltf(text);
    validation = "loaded by tinygltf: " + std::to_string(s.triangles) + " triangles";
  } else {
    throw InputError("--format: unknown format '" + o.format + "' (expected ardupilot-lua, px4-params, urdf or gltf)");
  }
  std::ofstream f(o.output);
  if (!f) throw InputError("-o: cannot write '" + o.output + "'");
  f << text;
  f.close();
  if (!f) throw InputError("-o: cannot write '" + o.output + "'");
  if (o.json) {
    print_json({{"name", c.name()},
                {"format", o.format},
                {"file", o.output},
                {"bytes", text.size()},
                {"dof", dof},
                {"modules", c.size()},
                {"validation", validation},
                {"warnings", warnings}});
  } else {
    std::cout << "wrote " << o.format << " export of " << c.name() << " (" << c.size() << " modules, " << dof
              << "DOF) to " << o.output << " [" << validation << "]\n";
    for (const std::string& w : warnings) std::cout << "warning: " << w << "\n";
  }
  *code = ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<ExportCli>();
  auto* cmd = app.add_subcommand(
      "export",
      "Export a configuration. ardupilot-lua: scripting frame (FRAME_CLASS 15 MotorsMatrix:add_motor_raw + "
      "set_throttle_factor for 4DOF, FRAME_CLASS 16 Motors_6DoF:add_motor for 6DOF) with factors from the "
      "allocation matrix (--allocation, default pinv), parameter lines as comments. px4-params: CA_ROTOR_COUNT "
      "and CA_ROTORn_PX/PY/PZ/AX/AY/AZ/CT/KM (FRD, KM + for CCW) as param set-default lines; PX4 recomputes "
      "its own allocation, and at most 12 rotors are supported (warned). urdf: one link per module and a "
      "continuous rotor joint per module (validated with liburdfdom). gltf: glTF 2.0 mesh of the frames and "
      "rotor discs (validated with tinygltf).");
  add_config_args(cmd, o->config);
  cmd->add_option("--format", o->format, "ardupilot-lua | px4-params | urdf | gltf")->required();
  cmd->add_option("-o,--output", o->output, "output file")->required();
  cmd->add_option("--allocation", o->allocation, "ardupilot-lua: pinv (default) | sphere | ellipse | power");
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("export", setup);

}  // namespace
}  // namespace dodeca::cli
