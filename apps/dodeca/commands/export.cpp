// `dodeca export CONFIG --format F -o FILE`: flight-stack and tool exports; `--format c -o DIR`:
// the C allocator, two files into a directory (docs/cli.md).

#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "schema_options.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

struct ExportCli {
  ConfigArgs config;
  SchemaOptions<api::ExportRequest> options;  ///< format, allocation, precision (api::export_schema)
  std::string output;
  bool json = false;
};

void run(const ExportCli& o, ExitCode* code) {
  if (o.output.empty()) throw InputError("-o: an output file is required");
  api::ExportRequest q;
  o.options.apply(q);
  if (q.format.empty()) throw InputError("--format: required (dodeca export --help lists the formats)");
  api::refuse_input_as_output(o.config, "-o", o.output);
  const Configuration c = load_config_args(o.config);
  const bool directory = api::is_directory_format(q.format);
  const api::ExportReport r = api::export_config(c, q);
  api::write_export(r, o.output);
  if (o.json) {
    print_json(api::to_json(r, o.output));
  } else {
    std::cout << "wrote " << q.format << " export of " << c.name() << " (" << c.size() << " modules, " << r.dof
              << "DOF) to " << o.output;
    if (directory) {
      std::cout << ":";
      for (const api::ExportFile& f : r.files) std::cout << " " << f.filename;
    }
    std::cout << " [" << r.validation << "]\n";
    for (const std::string& w : r.warnings) std::cout << "warning: " << w << "\n";
  }
  *code = ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<ExportCli>();
  auto* cmd = app.add_subcommand(
      "export",
      "Export a configuration. ardupilot-lua: scripting frame (FRAME_CLASS 15 MotorsMatrix:add_motor_raw + "
      "set_throttle_factor for 4DOF, FRAME_CLASS 16 Motors_6DoF:add_motor for 6DOF) with factors from the "
      "allocation matrix (--allocation, default pinv), parameter lines as comments. ardupilot-params: the "
      "parameter file for that frame (FRAME_CLASS, SCR_ENABLE, SERVOn_FUNCTION, MOT_PWM_*, linear thrust, "
      "MOT_THST_HOVER, ATC_RAT_*/ATC_ANG_* gains from dodeca's model-based tuning). px4-params: CA_ROTOR_COUNT "
      "and CA_ROTORn_PX/PY/PZ/AX/AY/AZ/CT/KM (FRD, KM + for CCW) as param set-default lines; PX4 recomputes "
      "its own allocation, and at most 12 rotors are supported (warned). urdf: base_link with the frames' mass and "
      "inertia, a propeller link on a continuous joint per module (validated with liburdfdom). gltf: glTF 2.0 mesh "
      "of the frames and rotor discs (validated with tinygltf). mjcf: MuJoCo model, one free body with an "
      "actuator per rotor whose force for ctrl = u is the wrench M_tt u, keyframe hover (loaded by MuJoCo). sdf: "
      "SDFormat 1.9 for Gazebo / PX4 gz SITL with a multicopter motor plugin per rotor (loaded by libsdformat). "
      "c: the vehicle's allocator for a flight controller, C99 without heap or global state, written as "
      "DIR/dodeca_allocator.h and DIR/dodeca_allocator.c (-o is a directory): the matrix method (C from "
      "--allocation) and the box-constrained WLS of the library, float unless --precision double. "
      "docs/exports.md says how to open each in its tool.");
  add_config_args(cmd, o->config);
  o->options.add(cmd, api::export_schema());
  cmd->add_option("-o,--output", o->output, "output file (c: output directory, created if missing)")->required();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("export", setup);

}  // namespace
}  // namespace dodeca::cli
