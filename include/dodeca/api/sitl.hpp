#pragma once
/// @file Capability "sitl": the vehicle as the physics of ArduPilot's JSON SITL backend (a UDP
/// server, sim/sitl_server.hpp) until Ctrl-C or an idle timeout, with its CSV log; and the
/// ArduPilot parameter file that goes with the scripting frame (`export --format
/// ardupilot-params`): the frame, the PWM mapping and the gains of dodeca's model-based tuning in
/// ArduPilot's units (docs/flight.md, "Fly it in ArduPilot SITL").

#include <functional>
#include <string>

#include "dodeca/api/schema.hpp"
#include "dodeca/cancel.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/sim/rigid_body.hpp"
#include "dodeca/sim/sitl_server.hpp"
#include "dodeca/sim/wake.hpp"
#include "dodeca/types.hpp"

namespace dodeca::api {

struct SitlRequest {
  int port = 9002;                     ///< UDP port ArduPilot sends to (0: a free one)
  std::string address = "127.0.0.1";   ///< IPv4 address to listen on
  std::string engine = "rk4";          ///< rk4 | mujoco
  bool wake = false;                   ///< rotor-wake thrust-loss model
  double wake_loss = sim::kDefaultWakeLoss;
  double motor_tau = sim::kDefaultMotorTimeConstant;
  int pwm_min = 1000;                  ///< µs of u_min (MOT_PWM_MIN)
  int pwm_max = 2000;                  ///< µs of u_max (MOT_PWM_MAX)
  double idle_timeout = 0.0;           ///< s without a packet, once one came, that end the run (0: never)
  std::string log;                     ///< non-empty: the CSV log of every frame, written atomically at the end
  CancelToken cancel;                  ///< request(): the run ends (Ctrl-C)
  std::function<void(const std::string&)> status;  ///< status lines, or empty
  std::function<void(int port)> on_listening;      ///< called once the socket is bound, with its port
};

/// The computation options of SitlRequest: port, address, engine, wake, wake_loss, motor_tau,
/// pwm_min, pwm_max, idle_timeout (engine, wake, wake_loss and motor_tau are simulate's fields).
[[nodiscard]] const Schema<SitlRequest>& sitl_schema();

struct SitlReport {
  std::string name;
  std::string engine;
  int port = 0;
  sim::SitlStats stats;
  std::string log;  ///< the CSV written, or empty
};

/// Serves until q.cancel is requested (stats.interrupted) or the idle timeout passes. The log is
/// complete in both cases. @throws InputError for a bad option, a port that cannot be bound or a
/// log that cannot be written.
[[nodiscard]] SitlReport run_sitl(const Configuration& c, const SitlRequest& q);

/// The ArduPilot parameter file (`export --format ardupilot-params`) for the scripting frame of
/// `ardupilot-lua` exported with the same allocation matrix C. @throws what export does.
[[nodiscard]] std::string ardupilot_param_file(const Configuration& c, const AllocationMatrix& C, int dof,
                                               const std::string& allocation_name);

}  // namespace dodeca::api
