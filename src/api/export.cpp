#include "dodeca/api/export.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "dodeca/api/sitl.hpp"
#include "dodeca/atomic_file.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/allocation/realtime.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/c_allocator.hpp"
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


/// The C allocator: its files, around the hover input of the other exports, with the allocation
/// matrix of `q.allocation` and the WLS problem of the library's WlsAllocator.
void c_export(const Configuration& c, const ExportRequest& q, ExportReport& r) {
  if (q.precision != "float" && q.precision != "double")
    throw InputError("--precision: expected float or double, got '" + q.precision + "'");
  if (c.size() > io::kCAllocatorMaxRotors)  // before the allocation program, which could take long
    throw InputError("--format c: the configuration has " + std::to_string(c.size()) +
                     " rotors; the generated allocator supports at most " + std::to_string(io::kCAllocatorMaxRotors));
  const allocation::WlsOptions wls;
  io::CAllocatorOptions o;
  o.allocation_name = q.allocation;
  o.double_precision = q.precision == "double";
  o.wls.axis_weights = wls.axis_weights;
  o.wls.gamma = wls.gamma;
  o.wls.max_iterations = wls.max_iterations;
  o.wls.dual_tolerance = wls.dual_tolerance;
  std::string warning;
  const VectorX u_h = io::export_hover_input(c, &warning);
  if (!warning.empty()) r.warnings.push_back(warning);
  const io::CAllocatorFiles f = io::c_allocator(c, allocation_for(c, q.allocation), u_h, o);
  r.files = {{io::kCAllocatorHeaderName, f.header}, {io::kCAllocatorSourceName, f.source}};
  r.text = f.source;
  r.filename = io::kCAllocatorSourceName;
  r.allocation = q.allocation;
  r.precision = q.precision;
  r.config_hash = f.config_hash;
  r.iteration_bound = o.wls.max_iterations;
  r.validation = "C99, " + q.precision + ", " + std::to_string(c.size()) + " rotors, " + std::to_string(f.dof) +
                 "DOF WLS, at most " + std::to_string(o.wls.max_iterations) + " iterations";
}

}  // namespace

const std::vector<std::string>& export_formats() {
  static const std::vector<std::string> kFormats{"ardupilot-lua", "ardupilot-params", "px4-params", "urdf",
                                                 "gltf",          "mjcf",             "sdf"};
  return kFormats;
}

const std::vector<std::string>& directory_export_formats() {
  static const std::vector<std::string> kFormats{"c"};
  return kFormats;
}

bool is_directory_format(const std::string& format) {
  for (const std::string& f : directory_export_formats())
    if (f == format) return true;
  return false;
}

const Schema<ExportRequest>& export_schema() {
  using R = ExportRequest;
  static const Schema<R> kSchema{
      "export",
      {
          {{"format", "", "what to write (docs/exports.md)", {}, [] {
              std::vector<std::string> all = export_formats();
              for (const std::string& f : directory_export_formats()) all.push_back(f);
              return all;
            }(), {}, "none (required)"},
           &R::format},
          {{"allocation", "",
            "ardupilot-lua, ardupilot-params and c: the allocation matrix C, from the allocation library", {},
            {"pinv", "sphere", "ellipse", "power"}, {}, ""},
           &R::allocation},
          {{"precision", "", "c: the floating-point type of the generated allocator", {}, {"float", "double"}, {}, ""},
           &R::precision},
      },
      [](R& r, const std::vector<std::string>& given) {
        const bool precision = std::find(given.begin(), given.end(), "precision") != given.end();
        if (precision && !is_directory_format(r.format))
          throw InputError("--precision: only for --format c (the generated C allocator), not " + r.format);
      }};
  return kSchema;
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
  } else if (q.format == "ardupilot-params") {
    r.text = ardupilot_param_file(c, allocation_for(c, q.allocation), r.dof, q.allocation);
    r.validation =
        "FRAME_CLASS " + std::string(r.dof >= 6 ? "16" : "15") + ", SERVO1.." + std::to_string(c.size()) + "_FUNCTION";
    ext = ".parm";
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
  } else if (q.format == "c") {
    c_export(c, q, r);
    return r;
  } else {
    std::string list;
    for (const std::string& f : export_formats()) list += (list.empty() ? "" : ", ") + f;
    for (const std::string& f : directory_export_formats()) list += ", " + f;
    throw InputError("--format: unknown format '" + q.format + "' (expected one of " + list + ")");
  }
  r.filename = file_stem(c.name()) + ext;
  return r;
}

void write_export(const ExportReport& r, const std::string& path) {
  if (!is_directory_format(r.format)) {
    if (!write_file_atomically(path, r.text)) throw InputError("-o: cannot write '" + path + "'");
    return;
  }
  std::error_code ec;
  const std::filesystem::path dir(path);
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError("-o: '" + path + "' exists and is not a directory (format " + r.format +
                     " writes its files into a directory)");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("-o: cannot create the directory '" + path + "' (" + ec.message() + ")");
  for (const ExportFile& f : r.files)
    if (!write_file_atomically(dir / f.filename, f.text))
      throw InputError("-o: cannot write '" + (dir / f.filename).string() + "'");
}

nlohmann::json to_json(const ExportReport& r, const std::string& file) {
  std::size_t bytes = r.text.size();
  if (!r.files.empty()) {
    bytes = 0;
    for (const ExportFile& f : r.files) bytes += f.text.size();
  }
  nlohmann::json j = {{"name", r.name},         {"format", r.format},   {"file", file},         {"bytes", bytes},
                      {"dof", r.dof},           {"modules", r.modules}, {"validation", r.validation},
                      {"warnings", r.warnings}};
  if (!r.files.empty()) {
    nlohmann::json files = nlohmann::json::array();
    for (const ExportFile& f : r.files)
      files.push_back({{"file", file.empty() ? f.filename : (std::filesystem::path(file) / f.filename).string()},
                       {"bytes", f.text.size()}});
    j["files"] = files;
    j["allocation"] = r.allocation;
    j["precision"] = r.precision;
    j["config_hash"] = r.config_hash;
    j["iteration_bound"] = r.iteration_bound;
  }
  return j;
}

}  // namespace dodeca::api
