#pragma once
/// @file The flight engines: what integrates the vehicle's rigid body (eqs. 7–9) between two
/// control steps. `rk4` is dodeca's own fixed-step Runge–Kutta (rigid_body.hpp); `mujoco` steps
/// the vehicle's MJCF model in MuJoCo (mujoco_engine.hpp). The controller, the allocator, the motor
/// lag, the wake, wind, payload and rotor failures are dodeca's in both.

#include <memory>
#include <string>
#include <vector>

#include "dodeca/sim/rigid_body.hpp"

namespace dodeca::sim {

enum class Engine { kRk4, kMujoco };

[[nodiscard]] const char* to_string(Engine e) noexcept;
/// The engine names, in the order of the Engine values: rk4, mujoco.
[[nodiscard]] const std::vector<std::string>& engine_names();
/// "rk4" | "mujoco". @throws InputError listing the allowed names.
[[nodiscard]] Engine engine_from_string(const std::string& name);

/// The engine `e` for `plant`. kMujoco loads `mujoco_model` (MJCF text, io::mjcf with
/// modules_as_bodies = false) and checks it against the plant. @throws InputError naming what is
/// wrong (an invalid plant or τ_m, an empty or mismatched MuJoCo model, MuJoCo's load error).
[[nodiscard]] std::unique_ptr<BodyEngine> make_body_engine(Engine e, const PlantModel& plant,
                                                           double motor_time_constant_s,
                                                           const std::string& mujoco_model);

}  // namespace dodeca::sim
