#include "dodeca/api/export.hpp"

#include <fstream>

#include "dodeca/atomic_file.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/exports.hpp"
#include "dodeca/io/mjcf.hpp"
#include "dodeca/io/sdf.hpp"
#include "dodeca/sim/mujoco_engine.hpp"
#include "dodeca/sim/rigid_body.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

/// The allocation matrix for the ArduPilot factors: pinv, or a method of the allocation library.
AllocationMatrix allocation_for(const Configuration& c, const std::string& method_name) {
  const allocation::Method method = allocation::method_from_string(method_name);
  if (method == allocation::Method::kPinv) return dynamics::pseudo_inverse(actuation_matrix(c));
  allocation::AllocateOptions ao;
  ao.method = method;
  const allocation::AllocationSummary s = allocation::allocate(allocation::prepare(allocation::make_problem(c)), ao);
  if (s.result.status == SolveStatus::kInfeasible)
    throw InfeasibleError("export --allocation " + method_name + ": the program is infeasible (" +
                          s.result.solver_status + ")");
  if (s.result.status == SolveStatus::kLimit || s.result.status == SolveStatus::kFailure)
    throw SolverError("export --allocation " + method_name + ": " + s.result.solver + " status " +
                      s.result.solver_status,
                      s.result.status, s.result.solver_status);
  return s.result.C;
}

/// A file-name stem from a configuration name: letters, digits, '-', '_' and '.' kept.
std::string file_stem(const std::string& name) {
  std::string s;
  for (unsigned char ch : name) s += (std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.') ? static_cast<char>(ch) : '_';
  return s.empty() ? "vehicle" : s;
}

/// "2.2.2" from mj_version()'s 222.
std::string mujoco_version(int v) {
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

}  // namespace

const std::vector<std::string>& export_formats() {
  static const std::vector<std::string> kFormats{"ardupilot-lua", "px4-params", "urdf", "gltf", "mjcf", "sdf"};
  return kFormats;
}

ExportReport export_config(const Configuration& c, const ExportRequest& q) {
  ExportReport r;
  r.name = c.name();
  r.format = q.format;
  r.modules = c.size();
  r.dof = degrees_of_freedom(actuation_matrix(c));
  std::string ext;
  if (q.format == "ardupilot-lua") {
    r.text = io::ardupilot_lua(c, allocation_for(c, q.allocation), r.dof, q.allocation);
    r.validation = "FRAME_CLASS " + std::string(r.dof >= 6 ? "16 (Motors_6DoF)" : "15 (MotorsMatrix)");
    ext = ".lua";
  } else if (q.format == "px4-params") {
    r.text = io::px4_params(c, &r.warnings);
    r.validation = "CA_ROTOR_COUNT " + std::to_string(c.size());
    ext = ".params";
  } else if (q.format == "urdf") {
    r.text = io::urdf(c);
    const io::UrdfSummary s = io::parse_urdf(r.text);
    r.validation = "parsed by liburdfdom: " + std::to_string(s.links) + " links, " + std::to_string(s.joints) + " joints";
    ext = ".urdf";
  } else if (q.format == "gltf") {
    r.text = io::gltf(c);
    const io::GltfSummary s = io::parse_gltf(r.text);
    r.validation = "loaded by tinygltf: " + std::to_string(s.triangles) + " triangles";
    ext = ".gltf";
  } else if (q.format == "mjcf") {
    std::string warning;
    r.text = io::mjcf(c, io::export_hover_input(c, &warning));
    if (!warning.empty()) r.warnings.push_back(warning);
    const sim::MujocoSummary s = sim::load_mujoco_model(r.text);
    r.validation = "loaded by MuJoCo " + mujoco_version(s.version) + ": " + std::to_string(s.bodies - 1) + " bodies, " +
                   std::to_string(s.actuators) + " actuators";
    ext = ".xml";
  } else if (q.format == "sdf") {
    r.text = io::sdf(c, sim::kDefaultMotorTimeConstant);
    const io::SdfSummary s = io::parse_sdf(r.text);
    r.validation = "loaded by libsdformat: " + std::to_string(s.links) + " links, " + std::to_string(s.joints) +
                   " joints, " + std::to_string(s.motor_plugins) + " motor plugins";
    if (c.size() > io::kPx4MaxRotors)
      r.warnings.push_back("the configuration has " + std::to_string(c.size()) + " rotors; PX4's gz SITL drives at most " +
                           std::to_string(io::kPx4MaxRotors) + " (CA_ROTOR_COUNT), Gazebo itself any number");
    ext = ".sdf";
  } else {
    std::string list;
    for (const std::string& f : export_formats()) list += (list.empty() ? "" : ", ") + f;
    throw InputError("--format: unknown format '" + q.format + "' (expected one of " + list + ")");
  }
  r.filename = file_stem(c.name()) + ext;
  return r;
}

void write_export(const ExportReport& r, const std::string& path) {
  if (!write_file_atomically(path, r.text)) throw InputError("-o: cannot write '" + path + "'");
}

nlohmann::json to_json(const ExportReport& r, const std::string& file) {
  return {{"name", r.name},         {"format", r.format},   {"file", file},         {"bytes", r.text.size()},
          {"dof", r.dof},           {"modules", r.modules}, {"validation", r.validation},
          {"warnings", r.warnings}};
}

}  // namespace dodeca::api
