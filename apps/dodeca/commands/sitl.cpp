// `dodeca sitl CONFIG`: the vehicle as the physics of ArduPilot's JSON SITL backend (docs/cli.md,
// docs/flight.md "Fly it in ArduPilot SITL").

#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/api/sitl.hpp"
#include "dodeca/status.hpp"
#include "schema_options.hpp"

namespace dodeca::cli {
namespace {

struct SitlCli {
  ConfigArgs config;
  SchemaOptions<api::SitlRequest> options;  ///< every computation option (api::sitl_schema)
  std::string log;
  bool json = false;
};

void run(const SitlCli& o, ExitCode* code) {
  api::refuse_input_as_output(o.config, "--log", o.log);
  const Configuration c = load_config_args(o.config);
  api::SitlRequest q;
  o.options.apply(q);
  q.log = o.log;
  q.cancel = interrupt_token();
  q.status = [](const std::string& line) { std::cerr << "dodeca sitl: " << line << std::endl; };
  std::cerr << "dodeca sitl: " << c.name() << " (" << c.size() << " modules), engine " << q.engine
            << (q.wake ? ", wake on" : "") << ", motor lag " << q.motor_tau << " s, PWM " << q.pwm_min << ".."
            << q.pwm_max << " -> u " << c.params().u_min << ".." << c.params().u_max << std::endl;
  const api::SitlReport r = api::run_sitl(c, q);
  std::cerr << "dodeca sitl: " << (r.stats.interrupted ? "interrupted" : "idle timeout") << ": "
            << sim::summary(r.stats) << "\n";
  if (o.json) {
    const sim::SitlStats& s = r.stats;
    print_json({{"name", r.name},
                {"engine", r.engine},
                {"port", r.port},
                {"packets", s.packets},
                {"frames", s.frames},
                {"resent", s.resent},
                {"restarts", s.restarts},
                {"dropped", {{"size", s.dropped_size}, {"magic", s.dropped_magic}, {"frame_rate", s.dropped_rate}}},
                {"frame_rate", s.frame_rate},
                {"channels", s.channels},
                {"interrupted", s.interrupted},
                {"log", r.log}});
  } else if (!r.log.empty()) {
    std::cout << "log written to " << r.log << " (" << r.stats.frames << " frames)\n";
  }
  *code = r.stats.interrupted ? ExitCode::kInterrupted : ExitCode::kOk;
}

void setup(CLI::App& app, ExitCode* code) {
  auto o = std::make_shared<SitlCli>();
  auto* cmd = app.add_subcommand(
      "sitl",
      "Fly the configuration in ArduPilot's software-in-the-loop simulator: dodeca is the physics of its JSON "
      "backend (sim_vehicle.py -v ArduCopter --model JSON:127.0.0.1). Listens for ArduPilot's servo packets on UDP "
      "(16 channels, or 32 with SERVO_32_ENABLE); each advances the vehicle by 1/frame_rate (lockstep) with servo "
      "output i+1 driving module i, u = u_min + (pwm - pwm_min)/(pwm_max - pwm_min) (u_max - u_min), and is answered "
      "with the IMU, NED position and velocity and the FRD attitude. The vehicle starts resting on the ground; a "
      "lower frame_count (SITL restarted) resets it. Bad packets are dropped and counted. Status on stderr. Runs "
      "until Ctrl-C (exit 130) or --idle-timeout (exit 0); the --log CSV is complete either way. Load the frame and "
      "the gains with `dodeca export --format ardupilot-lua` and `--format ardupilot-params` (docs/flight.md).");
  add_config_args(cmd, o->config);
  o->options.add(cmd, api::sitl_schema());
  cmd->add_option("--log", o->log, "write every frame to this CSV file (at the end, atomically)");
  cmd->add_flag("--json", o->json, "print one JSON object with the counts at the end");
  cmd->callback([o, code] { run(*o, code); });
}

DODECA_REGISTER_COMMAND("sitl", setup);

}  // namespace
}  // namespace dodeca::cli
