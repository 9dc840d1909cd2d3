#pragma once
/// @file Exports of a configuration to flight stacks (ArduPilot scripting frames, PX4 control
/// allocation parameters) and to tools (URDF, glTF 2.0). Text in, text out: the library never
/// writes files or prints; the CLI does.
///
/// Frame conventions: dodeca's body frame B is x forward, y left, z up (docs/notation.md). ArduPilot and
/// PX4 use FRD (x forward, y right, z down): v_FRD = diag(1, −1, −1) v_B. Torques and rates map
/// the same way (a rotation by 180° about x).

#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io {

/// PX4's largest CA_ROTOR_COUNT (control allocation rotors, PX4 v1.13+).
inline constexpr int kPx4MaxRotors = 12;

/// Converts a body vector to FRD.
[[nodiscard]] Vector3 body_to_frd(const Vector3& v);

/// ArduPilot scripting frame (Lua).
/// 4DOF (dof < 6): FRAME_CLASS 15, one `MotorsMatrix:add_motor_raw(i, roll, pitch, yaw, order)` and
/// `MotorsMatrix:set_throttle_factor(i, throttle)` per rotor, then `MotorsMatrix:init(n)`.
/// 6DOF: FRAME_CLASS 16, `Motors_6DoF:add_motor(i, roll, pitch, yaw, throttle, forward, right,
/// false, order)` and `Motors_6DoF:init(n)`. Factors are the columns of the allocation matrix C
/// (n × 6, u = u^h + C (t − t^h)) in FRD, roll/pitch/yaw normalised to a largest magnitude of 0.5
/// and throttle/forward/right to 1 (ArduPilot's factor ranges). The parameter lines
/// (FRAME_CLASS, SCR_ENABLE) head the script as comments.
/// @throws InputError if C has the wrong size or a 4DOF throttle factor is negative.
[[nodiscard]] std::string ardupilot_lua(const Configuration& c, const AllocationMatrix& C, int dof,
                                        const std::string& allocation_name);

/// The parameter lines ArduPilot needs for the script, "NAME VALUE" per line.
[[nodiscard]] std::string ardupilot_params(int dof);

/// PX4 control-allocation geometry as airframe `param set-default` lines: CA_AIRFRAME,
/// CA_ROTOR_COUNT and, per rotor, CA_ROTORn_PX/PY/PZ (FRD, metres, from the centre of mass),
/// CA_ROTORn_AX/AY/AZ (thrust axis, FRD), CA_ROTORn_CT (N at full output: thrust = CT u², u the
/// normalised speed, so CT = k_th) and CA_ROTORn_KM (= k_to / k_th, positive for CCW rotors,
/// negative for CW, PX4's convention). `warnings` receives the notes also written as comments:
/// PX4 recomputes its own allocation from this geometry, and rotor counts above kPx4MaxRotors.
[[nodiscard]] std::string px4_params(const Configuration& c, std::vector<std::string>* warnings = nullptr);

/// URDF: link `base_link` at the centre of mass with the frame's part of spinning_rotor_split(c)
/// (simulator_parts.hpp) and per module a visual and a collision sphere of the frame inradius at
/// p_i; per module a link `rotor_i` (the propeller disc, with its small inertia) on a continuous
/// joint `rotor_i_spin` at p_i whose axis is the rotor direction η_i, signed so that a positive
/// joint velocity is the rotor's spin (CCW about +η for ε = −1). Every link has an inertial, and
/// the links add up to m_κ and J_κ (eqs. 3–4).
[[nodiscard]] std::string urdf(const Configuration& c);

/// glTF 2.0 (JSON with an embedded base64 buffer): the dodecahedron frames as thin square tubes
/// along their edges and the rotor discs (39.3 cm propeller), CW and CCW discs in two colours.
/// glTF is Y-up: (x, y, z)_B ↦ (x, z, −y).
[[nodiscard]] std::string gltf(const Configuration& c);

/// What a parsed URDF contains (validation with liburdfdom).
struct UrdfSummary {
  int links = 0;
  int joints = 0;
  int continuous_joints = 0;
  double total_mass_kg = 0.0;
  std::string name;
};
/// Parses `xml` with liburdfdom. @throws InputError with urdfdom's verdict if it does not parse.
[[nodiscard]] UrdfSummary parse_urdf(const std::string& xml);

/// What a loaded glTF contains (validation with tinygltf).
struct GltfSummary {
  int meshes = 0;
  int primitives = 0;
  int triangles = 0;
  int vertices = 0;
  Vector3 min_B = Vector3::Zero();  ///< bounding box, converted back to the body frame (m)
  Vector3 max_B = Vector3::Zero();
};
/// Loads `json` with tinygltf (Debian's libtinygltf). @throws InputError with tinygltf's error.
[[nodiscard]] GltfSummary parse_gltf(const std::string& json);

}  // namespace dodeca::io
