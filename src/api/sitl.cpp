#include "dodeca/api/sitl.hpp"

#include <optional>

#include "dodeca/api/limits.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/ardupilot_params.hpp"
#include "dodeca/io/mjcf.hpp"
#include "dodeca/sim/allocator.hpp"
#include "dodeca/sim/controller.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {

const Schema<SitlRequest>& sitl_schema() {
  using R = SitlRequest;
  static const Schema<R> kSchema{
      "sitl",
      {
          {{"port", "", "UDP port ArduPilot's JSON backend sends to (0: a free one, printed)", limits::kPort, {}, {}, ""},
           &R::port},
          {{"address", "", "IPv4 address to listen on", {}, {}, {}, ""}, &R::address},
          {engine_field(), &R::engine},
          {wake_field(), &R::wake},
          {wake_loss_field(), &R::wake_loss},
          {motor_tau_field(), &R::motor_tau},
          {{"pwm_min", "µs", "PWM of the lowest input u_min (MOT_PWM_MIN)", limits::kPwmMin, {}, {}, ""}, &R::pwm_min},
          {{"pwm_max", "µs", "PWM of the highest input u_max (MOT_PWM_MAX)", limits::kPwmMax, {}, {}, ""}, &R::pwm_max},
          {{"idle_timeout", "s", "end the run (exit 0) this long after the last packet (0: run until Ctrl-C)",
            limits::kIdleTimeout, {}, {}, ""},
           &R::idle_timeout},
      }};
  return kSchema;
}

SitlReport run_sitl(const Configuration& c, const SitlRequest& q) {
  check(limits::kPort, q.port);
  check(limits::kPwmMin, q.pwm_min);
  check(limits::kPwmMax, q.pwm_max);
  check(limits::kIdleTimeout, q.idle_timeout);
  check(limits::kMotorTau, q.motor_tau);
  check(limits::kWakeLoss, q.wake_loss);
  if (q.pwm_max <= q.pwm_min)
    throw InputError("--pwm-max: must exceed --pwm-min (" + std::to_string(q.pwm_min) + "), got " +
                     std::to_string(q.pwm_max));
  sim::SitlOptions so;
  so.engine = sim::engine_from_string(q.engine);
  so.mujoco_model = engine_model(c, so.engine, sim::kSitlMaxSubstep);
  so.motor_time_constant_s = q.motor_tau;
  so.wake.enabled = q.wake;
  so.wake.loss_per_overlap = q.wake_loss;
  so.pwm_min = q.pwm_min;
  so.pwm_max = q.pwm_max;
  sim::SitlVehicle vehicle(sim::plant_from_configuration(c), so);
  // The log is opened first: a bad path fails before ArduPilot connects.
  std::optional<sim::SitlCsvWriter> log;
  if (!q.log.empty()) log.emplace(q.log, c.size());
  sim::SitlServerOptions o;
  o.address = q.address;
  o.port = q.port;
  o.idle_timeout_s = q.idle_timeout;
  o.cancel = q.cancel;
  o.status = q.status;
  if (log)
    o.on_frame = [&log](std::uint32_t frame, const sim::SitlSensors& s, const sim::SitlVehicle& v) { log->add(frame, s, v); };
  sim::SitlServer server(vehicle, o);
  if (q.on_listening) q.on_listening(server.port());
  SitlReport r;
  r.name = c.name();
  r.engine = q.engine;
  r.port = server.port();
  r.stats = server.run();
  if (log) {
    log->commit();
    r.log = q.log;
  }
  return r;
}

std::string ardupilot_param_file(const Configuration& c, const AllocationMatrix& C, int dof,
                                 const std::string& allocation_name) {
  const sim::PlantModel plant = sim::plant_from_configuration(c);
  io::ArdupilotParamInput in;
  in.dof = dof;
  in.allocation_name = allocation_name;
  in.hover_input = io::export_hover_input(c);
  // The gains `dodeca simulate` derives with the same allocation and the default motor lag.
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = plant.mass_kg * kGravity;
  // The authority is that of C around u^h, as in dodeca's own loop with this allocation.
  const sim::MatrixAllocator alloc(C, in.hover_input, t_h, plant.u_min, plant.u_max, allocation_name);
  const sim::ControlMode mode = dof >= 6 ? sim::ControlMode::kFullyActuated : sim::ControlMode::kUnderactuated;
  const sim::ControllerGains g = sim::tune_gains(plant, alloc, mode, sim::kDefaultMotorTimeConstant);
  for (int a = 0; a < 3; ++a) {
    io::AxisTuning& t = in.axes[static_cast<std::size_t>(a)];
    t.inertia_kgm2 = plant.inertia_kgm2(a, a);
    t.k_att = g.k_att(a);
    t.k_rate = g.k_rate(a);
    t.ki_rate = g.ki_rate(a);
    t.rate_integral_limit_nm = g.max_rate_integral_fraction * g.torque_authority(a);
    t.torque_authority_nm = g.torque_authority(a);
    in.rate_bandwidth[a] = g.rate_bandwidth(a);
  }
  return io::ardupilot_param_text(c, io::ardupilot_factors(c, C, dof), in);
}

}  // namespace dodeca::api
