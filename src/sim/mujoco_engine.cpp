#include "dodeca/sim/mujoco_engine.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "dodeca/status.hpp"

namespace dodeca::sim {
namespace {

/// MuJoCo's error handler exits the process by default and its warning handler appends to
/// MUJOCO_LOG.TXT in the working directory. dodeca turns errors into exceptions and reads
/// warnings from mjData instead (a bad acceleration is reported as a divergence).
[[noreturn]] void throw_mujoco_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo: ") + msg); }
void ignore_mujoco_warning(const char*) {}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = ignore_mujoco_warning;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// mj_loadXML from memory: the text is the one file of a virtual file system.
ModelPtr load(const std::string& xml) {
  install_handlers();
  if (xml.empty()) throw InputError("mujoco: the MJCF model is empty");
  constexpr const char* kName = "dodeca_model.xml";
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0)
    throw InputError("mujoco: cannot place the MJCF text in MuJoCo's virtual file system");
  const int k = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[k], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(kName, vfs.get(), error, sizeof error);
  } catch (const std::runtime_error& e) {
    mj_deleteVFS(vfs.get());
    throw InputError(std::string("mujoco: ") + e.what());
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError(std::string("mujoco: MuJoCo refused the model: ") + error);
  return ModelPtr(m);
}

/// Inertia of body b about its centre of mass, in the body's frame (MuJoCo stores principal
/// moments and the rotation to them).
Matrix3 body_inertia(const mjModel* m, int b) {
  const Eigen::Quaterniond q(m->body_iquat[4 * b], m->body_iquat[4 * b + 1], m->body_iquat[4 * b + 2],
                             m->body_iquat[4 * b + 3]);
  const Matrix3 R = q.normalized().toRotationMatrix();
  const Vector3 d(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
  return R * d.asDiagonal() * R.transpose();
}

}  // namespace

MujocoSummary load_mujoco_model(const std::string& mjcf) {
  const ModelPtr m = load(mjcf);
  MujocoSummary s;
  s.version = mj_version();
  s.bodies = m->nbody;
  s.actuators = m->nu;
  s.sites = m->nsite;
  s.geoms = m->ngeom;
  s.mass_kg = m->body_subtreemass[0];
  return s;
}

struct MujocoEngine::Impl {
  ModelPtr model;
  DataPtr data;
  int body = 1;  ///< the vehicle's body (the first after the world)
  double mass_kg = 0.0;
  double tau = 0.0;
  double u_min = 0.0, u_max = 1.0;
  VectorX u_sat;
};

MujocoEngine::MujocoEngine(const PlantModel& plant, double motor_time_constant_s, const std::string& mjcf)
    : impl_(std::make_unique<Impl>()) {
  if (const std::string why = plant.validate(); !why.empty()) throw InputError(why);
  if (!(motor_time_constant_s > 0.0) || !std::isfinite(motor_time_constant_s))
    throw InputError("motor_time_constant_s: must be finite and > 0, got " + std::to_string(motor_time_constant_s));
  Impl& e = *impl_;
  e.model = load(mjcf);
  mjModel* m = e.model.get();
  const int n = plant.rotors();
  if (m->nu != n)
    throw InputError("mujoco: the model has " + std::to_string(m->nu) + " actuators, the vehicle " + std::to_string(n) +
                     " rotors");
  if (m->nbody != 2 || m->nq != 7 || m->nv != 6)
    throw InputError("mujoco: the flight engine needs the one-body vehicle model (io::mjcf with modules_as_bodies = "
                     "false); this one has " + std::to_string(m->nbody - 1) + " bodies and " + std::to_string(m->nv) +
                     " degrees of freedom");
  const double rel_mass = std::abs(m->body_mass[e.body] - plant.mass_kg) / plant.mass_kg;
  const double rel_inertia =
      (body_inertia(m, e.body) - plant.inertia_kgm2).norm() / plant.inertia_kgm2.norm();
  if (rel_mass > kModelAgreement || rel_inertia > kModelAgreement)
    throw InputError("mujoco: the model's mass or inertia differs from the vehicle's (relative " +
                     std::to_string(std::max(rel_mass, rel_inertia)) + ", allowed 1e-6): it is not this vehicle's model");
  // A vehicle in free flight: no contacts, limits or passive forces, and the flight loop reads no
  // MuJoCo sensor; skipping those stages leaves the dynamics as they are.
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_WARMSTART | mjDSBL_SENSOR;
  e.data.reset(mj_makeData(m));
  e.mass_kg = plant.mass_kg;
  e.tau = motor_time_constant_s;
  e.u_min = plant.u_min;
  e.u_max = plant.u_max;
  e.u_sat.resize(n);
}

MujocoEngine::~MujocoEngine() = default;

void MujocoEngine::set_effectiveness(const VectorX& w) {
  mjModel* m = impl_->model.get();
  if (w.size() != m->nu)
    throw InputError("effectiveness: expected " + std::to_string(m->nu) + " entries, got " + std::to_string(w.size()));
  for (int i = 0; i < m->nu; ++i) m->actuator_gainprm[i * mjNGAIN] = w(i);
}

// Eqs. (7)–(9) integrated by MuJoCo: its free joint carries m_κ and J_κ, its actuators the columns
// of M_tt (Fact II.6); dodeca's state goes in and comes back out each step.
void MujocoEngine::step(RigidBodyState& s, const VectorX& u_cmd, const ExternalLoads& loads, double dt) {
  Impl& e = *impl_;
  mjModel* m = e.model.get();
  mjData* d = e.data.get();
  const int n = m->nu;
  if (u_cmd.size() != n || s.u.size() != n)
    throw InputError("u_cmd: expected " + std::to_string(n) + " entries, got " + std::to_string(u_cmd.size()));
  e.u_sat = u_cmd.cwiseMax(e.u_min).cwiseMin(e.u_max);
  // Exact first-order lag over the step, and its mean over the step as the held control.
  const double decay = std::exp(-dt / e.tau);
  const double mean_weight = e.tau / dt * (1.0 - decay);
  for (int i = 0; i < n; ++i) d->ctrl[i] = e.u_sat(i) + (s.u(i) - e.u_sat(i)) * mean_weight;
  for (int k = 0; k < 3; ++k) {
    d->qpos[k] = s.x(k);
    d->qvel[k] = s.v(k);
    d->qvel[3 + k] = s.omega(k);
  }
  d->qpos[3] = s.q.w();
  d->qpos[4] = s.q.x();
  d->qpos[5] = s.q.y();
  d->qpos[6] = s.q.z();
  m->body_mass[e.body] = e.mass_kg + loads.extra_mass_kg;
  // The free joint's generalised force: its first three entries are a force in I at the joint
  // (the centre of mass), the last three a torque in the body frame, so a body torque stays fixed
  // to the body through the integrator's stages, as in the rk4 engine.
  for (int k = 0; k < 3; ++k) {
    d->qfrc_applied[k] = loads.force_I(k);
    d->qfrc_applied[3 + k] = loads.torque_B(k);
  }
  m->opt.timestep = dt;
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  try {
    mj_step(m, d);
  } catch (const std::runtime_error& err) {
    throw SolverError(err.what(), SolveStatus::kFailure, "mj_step");
  }
  if (d->warning[mjWARN_BADQACC].number != bad_before) {
    // MuJoCo reset its state after a non-finite acceleration: report it as the flight loop sees
    // a diverged state.
    s.x.setConstant(std::nan(""));
    return;
  }
  for (int k = 0; k < 3; ++k) {
    s.x(k) = d->qpos[k];
    s.v(k) = d->qvel[k];
    s.omega(k) = d->qvel[3 + k];
  }
  s.q = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized();
  s.u = e.u_sat + (s.u - e.u_sat) * decay;
}

}  // namespace dodeca::sim
