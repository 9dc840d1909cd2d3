// The MJCF export read back by MuJoCo itself (Debian's libmujoco, mj_loadXML of the written
// file): mass, centre of mass, inertia, rotor sites and M_tt rebuilt from what MuJoCo compiled,
// and the acceptance check of the format: at the `hover` keyframe the vehicle is in equilibrium,
// and u_h + Δu gives the accelerations of the wrench M_tt Δu (F/m, J⁻¹τ).

#include <mujoco/mujoco.h>

#include <random>

#include "dodeca/config/module_params.hpp"
#include "dodeca/io/mjcf.hpp"
#include "export_cases.hpp"

namespace dodeca::exports_test {
namespace {

struct Loaded {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  ~Loaded() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

/// Loads the text from a file as a user would, and resets to the `hover` keyframe.
void load(const std::string& xml, const std::string& name, Loaded& out) {
  const TempFile f(name + ".xml", xml);
  char err[1024] = "";
  out.m = mj_loadXML(f.path().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(out.m, nullptr) << name << ": " << err;
  out.d = mj_makeData(out.m);
  const int key = mj_name2id(out.m, mjOBJ_KEY, "hover");
  ASSERT_GE(key, 0) << name;
  mj_resetDataKeyframe(out.m, out.d, key);
  mj_forward(out.m, out.d);
}

Matrix3 mat(const mjtNum* x) {
  Matrix3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = x[3 * r + c];
  return R;
}
Vector3 vec(const mjtNum* x) { return {x[0], x[1], x[2]}; }

/// The vehicle's body-frame wrench MuJoCo applies for the present ctrl: the free joint's
/// generalised force (world force, body-local torque) at the identity attitude of the keyframe.
Wrench actuator_wrench(const Loaded& l) {
  mj_forward(l.m, l.d);
  Wrench t;
  for (int k = 0; k < 6; ++k) t(k) = l.d->qfrc_actuator[k];
  return t;
}

void check_case(const Configuration& c) {
  SCOPED_TRACE(c.name());
  const VectorX u_h = io::export_hover_input(c);
  Loaded l;
  load(io::mjcf(c, u_h), c.name(), l);
  if (::testing::Test::HasFatalFailure()) return;
  const mjModel* m = l.m;
  const mjData* d = l.d;
  const int n = c.size();
  ASSERT_EQ(m->nu, n);
  ASSERT_EQ(m->nv, 6);  // one free joint: the vehicle floats

  // Mass properties from MuJoCo's compiled bodies, about the vehicle's origin.
  std::vector<Part> parts;
  const Vector3 origin = vec(d->xpos + 3);
  for (int b = 1; b < m->nbody; ++b) {
    const Matrix3 R = mat(d->ximat + 9 * b);
    const Vector3 I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    parts.push_back({m->body_mass[b], vec(d->xipos + 3 * b) - origin, R * I.asDiagonal() * R.transpose()});
  }
  const Part total = combine(parts);
  EXPECT_LT(std::abs(total.mass - vehicle_mass(c)) / vehicle_mass(c), kRebuilt);
  EXPECT_LT(total.com.norm(), kRebuilt * c.params().inradius_m);  // origin at the centre of mass
  EXPECT_LT(rel(total.inertia, vehicle_inertia(c)), kRebuilt);

  // Rotor sites (actuator i on site rotor_i) and M_tt column by column from MuJoCo's forces.
  ActuationMatrix M(6, n);
  for (int i = 0; i < n; ++i) {
    const int s = mj_name2id(m, mjOBJ_SITE, ("rotor_" + std::to_string(i)).c_str());
    ASSERT_GE(s, 0);
    EXPECT_EQ(m->actuator_trnid[2 * i], s) << "actuator " << i;
    EXPECT_LT((vec(d->site_xpos + 3 * s) - origin - c.position_m(i)).norm(), kRebuilt) << "rotor " << i;
    EXPECT_LT((mat(d->site_xmat + 9 * s).col(2) - c.rotor(i)).norm(), kRebuilt) << "rotor " << i;
    for (int k = 0; k < n; ++k) l.d->ctrl[k] = k == i ? 1.0 : 0.0;
    M.col(i) = actuator_wrench(l);
  }
  const ActuationMatrix M_ref = actuation_matrix(c);
  EXPECT_LT(rel(M, M_ref), kRebuilt);

  // Acceptance: hover is an equilibrium; u_h + Δu accelerates as the wrench M_tt Δu says.
  if (!hover_feasibility(c).feasible) return;
  for (int k = 0; k < n; ++k) l.d->ctrl[k] = u_h(k);
  mj_forward(l.m, l.d);
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(d->qacc[k]), 1e-6 * kGravity) << "qacc " << k;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-0.05, 0.05);
  VectorX du(n);
  for (int k = 0; k < n; ++k) du(k) = std::clamp(u_h(k) + U(rng), c.params().u_min, c.params().u_max) - u_h(k);
  for (int k = 0; k < n; ++k) l.d->ctrl[k] = u_h(k) + du(k);
  mj_forward(l.m, l.d);
  const Wrench t = M_ref * du;
  const Vector3 lin(d->qacc[0], d->qacc[1], d->qacc[2]), ang(d->qacc[3], d->qacc[4], d->qacc[5]);
  const Vector3 lin_ref = t.head<3>() / vehicle_mass(c), ang_ref = vehicle_inertia(c).inverse() * t.tail<3>();
  EXPECT_LT((lin - lin_ref).norm(), 1e-9 * std::max(1.0, lin_ref.norm()));
  EXPECT_LT((ang - ang_ref).norm(), 1e-9 * std::max(1.0, ang_ref.norm()));
}

TEST(MjcfInMujoco, EveryCaseRebuildsTheModelAndHovers) {
  int hovering = 0;
  for (const Configuration& c : all_cases()) {
    check_case(c);
    hovering += hover_feasibility(c).feasible ? 1 : 0;
  }
  // The acceptance check ran on every built-in and at least half of the random configurations.
  EXPECT_GE(hovering, static_cast<int>(builtin_list().size() + testing::random_test_configurations().size() / 2));
}

TEST(MjcfInMujoco, TheEngineFormAcceleratesAsTheExportedForm) {
  // The one-body model the mujoco flight engine steps and the exported per-module model give the
  // same accelerations for the same inputs.
  const Configuration c = builtin("omni-12");
  const VectorX u_h = io::export_hover_input(c);
  io::MjcfOptions engine_form;
  engine_form.modules_as_bodies = false;
  Loaded a, b;
  load(io::mjcf(c, u_h), "exported", a);
  load(io::mjcf(c, u_h, engine_form), "engine", b);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  EXPECT_EQ(b.m->nbody, 2);
  VectorX u = u_h;
  u(0) += 0.1;
  u(5) -= 0.07;
  for (Loaded* l : {&a, &b}) {
    for (int k = 0; k < c.size(); ++k) l->d->ctrl[k] = u(k);
    mj_forward(l->m, l->d);
  }
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a.d->qacc[k], b.d->qacc[k], 1e-9) << k;
}

TEST(MjcfInMujoco, WrongHoverInputSizeIsRefused) {
  EXPECT_THROW((void)io::mjcf(builtin("quadrotor"), VectorX::Zero(3)), InputError);
}

}  // namespace
}  // namespace dodeca::exports_test
