#include "dodeca/sim/flight_engine.hpp"

#include "dodeca/sim/mujoco_engine.hpp"
#include "dodeca/status.hpp"

namespace dodeca::sim {

const char* to_string(Engine e) noexcept { return e == Engine::kMujoco ? "mujoco" : "rk4"; }

const std::vector<std::string>& engine_names() {
  static const std::vector<std::string> kNames{to_string(Engine::kRk4), to_string(Engine::kMujoco)};
  return kNames;
}

Engine engine_from_string(const std::string& name) {
  for (Engine e : {Engine::kRk4, Engine::kMujoco})
    if (name == to_string(e)) return e;
  throw InputError("--engine: unknown engine '" + name + "' (expected rk4 or mujoco)");
}

std::unique_ptr<BodyEngine> make_body_engine(Engine e, const PlantModel& plant, double motor_time_constant_s,
                                             const std::string& mujoco_model) {
  if (e == Engine::kMujoco) return std::make_unique<MujocoEngine>(plant, motor_time_constant_s, mujoco_model);
  return std::make_unique<RigidBodyIntegrator>(plant, motor_time_constant_s);
}

}  // namespace dodeca::sim
