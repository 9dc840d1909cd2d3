// The URDF export read back by its consumers: liburdfdom (the ROS parser) rebuilds mass, centre
// of mass, inertia, rotor positions, directions, spins and M_tt; MuJoCo loads it and, told to keep
// the links (fusestatic="false", as docs/exports.md says), gives the vehicle's mass and inertia;
// check_urdf and `ign sdf -p` (URDF → SDF) accept it.

#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include "dodeca/io/exports.hpp"
#include "export_cases.hpp"

namespace dodeca::exports_test {
namespace {

Eigen::Quaterniond quat(const urdf::Rotation& q) { return {q.w, q.x, q.y, q.z}; }
Vector3 vec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

/// Every link's inertial in the base frame (the export's joints all hang from base_link).
void check_with_urdfdom(const Configuration& c, const std::string& text) {
  SCOPED_TRACE(c.name());
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->getRoot()->name, "base_link");
  const int n = c.size();
  std::vector<Part> parts;
  std::vector<Vector3> p(static_cast<std::size_t>(n)), eta(p);
  std::vector<double> spin(static_cast<std::size_t>(n));
  for (const auto& [name, link] : model->links_) {
    ASSERT_TRUE(link->inertial) << name << " has no inertial: PyBullet would give it 1 kg";
    ASSERT_GT(link->inertial->mass, 0.0) << name;
    Eigen::Quaterniond R = Eigen::Quaterniond::Identity();
    Vector3 t = Vector3::Zero();
    if (link->parent_joint) {
      const auto& o = link->parent_joint->parent_to_joint_origin_transform;
      EXPECT_EQ(link->parent_joint->parent_link_name, "base_link");
      R = quat(o.rotation);
      t = vec(o.position);
    }
    const auto& in = *link->inertial;
    const Matrix3 Rl = (R * quat(in.origin.rotation)).toRotationMatrix();
    Matrix3 J;
    J << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    parts.push_back({in.mass, t + R * vec(in.origin.position), Rl * J * Rl.transpose()});
    if (name.rfind("rotor_", 0) == 0) {
      const int i = std::stoi(name.substr(6));
      const auto& j = *link->parent_joint;
      ASSERT_EQ(j.type, urdf::Joint::CONTINUOUS) << name;
      const Vector3 axis = R * vec(j.axis);  // positive velocity = the spin: −ε η
      p[static_cast<std::size_t>(i)] = t;
      eta[static_cast<std::size_t>(i)] = R * Vector3::UnitZ();
      spin[static_cast<std::size_t>(i)] = -axis.dot(eta[static_cast<std::size_t>(i)]);
    }
  }
  const Part total = combine(parts);
  EXPECT_LT(std::abs(total.mass - vehicle_mass(c)) / vehicle_mass(c), kRebuilt);
  EXPECT_LT(total.com.norm(), kRebuilt * c.params().inradius_m);
  EXPECT_LT(rel(total.inertia, vehicle_inertia(c)), kRebuilt);
  for (int i = 0; i < n; ++i) {
    EXPECT_LT((p[static_cast<std::size_t>(i)] - c.position_m(i)).norm(), kRebuilt) << "rotor " << i;
    EXPECT_LT((eta[static_cast<std::size_t>(i)] - c.rotor(i)).norm(), kRebuilt) << "rotor " << i;
    EXPECT_NEAR(spin[static_cast<std::size_t>(i)], c.spin(i), kRebuilt) << "rotor " << i;
  }
  const auto& mp = c.params();
  EXPECT_LT(rel(actuation_from_rotors(p, eta, spin, mp.thrust_coefficient_n, mp.torque_coefficient_nm),
                actuation_matrix(c)),
            kRebuilt);
}

/// The element docs/exports.md tells MuJoCo users to add: keep every link as a body.
std::string with_mujoco_element(std::string urdf) {
  const std::string tag = "<robot name=";
  const std::size_t at = urdf.find('>', urdf.find(tag)) + 1;
  urdf.insert(at, "\n  <mujoco><compiler fusestatic=\"false\" discardvisual=\"false\"/></mujoco>");
  return urdf;
}

/// MuJoCo's compiled bodies: total mass and inertia about the centre of mass.
void check_in_mujoco(const Configuration& c, const std::string& text) {
  SCOPED_TRACE(c.name());
  char err[1024] = "";
  {
    const TempFile plain(c.name() + ".urdf", text);
    mjModel* m = mj_loadXML(plain.path().c_str(), nullptr, err, sizeof err);
    ASSERT_NE(m, nullptr) << err;  // loads as exported (MuJoCo welds a URDF's root to the world)
    mj_deleteModel(m);
  }
  const TempFile kept(c.name() + ".mujoco.urdf", with_mujoco_element(text));
  mjModel* m = mj_loadXML(kept.path().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  std::vector<Part> parts;
  for (int b = 1; b < m->nbody; ++b) {
    Matrix3 R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R(r, k) = d->ximat[9 * b + 3 * r + k];
    const Vector3 I(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    parts.push_back({m->body_mass[b], Vector3(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]),
                     R * I.asDiagonal() * R.transpose()});
  }
  EXPECT_EQ(m->nbody, 1 + 1 + c.size());  // world, base_link, the propellers
  EXPECT_EQ(m->njnt, c.size());           // one hinge per propeller
  const Part total = combine(parts);
  EXPECT_LT(std::abs(total.mass - vehicle_mass(c)) / vehicle_mass(c), kRebuilt);
  EXPECT_LT(total.com.norm(), kRebuilt * c.params().inradius_m);
  EXPECT_LT(rel(total.inertia, vehicle_inertia(c)), kRebuilt);
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(UrdfConsumers, LiburdfdomRebuildsTheModel) {
  for (const Configuration& c : all_cases()) check_with_urdfdom(c, io::urdf(c));
}

TEST(UrdfConsumers, MujocoLoadsItAndKeepsTheMassProperties) {
  for (const Configuration& c : all_cases()) check_in_mujoco(c, io::urdf(c));
}

TEST(UrdfConsumers, CheckUrdfAndIgnSdfAcceptIt) {
  for (const char* name : {"quadrotor", "tetra-hexadeca", "omni-12"}) {
    const Configuration c = builtin(name);
    const TempFile f(std::string(name) + ".urdf", io::urdf(c));
    std::string out;
    EXPECT_EQ(run("check_urdf " + f.path(), &out), 0) << out;
    EXPECT_NE(out.find("root Link: base_link has " + std::to_string(c.size()) + " child(ren)"), std::string::npos)
        << out;
    EXPECT_EQ(run("ign sdf -p " + f.path(), &out), 0) << out;
    EXPECT_NE(out.find("<sdf version"), std::string::npos) << out;
    EXPECT_NE(out.find("<joint name='rotor_" + std::to_string(c.size() - 1) + "_spin' type='revolute'>"),
              std::string::npos)
        << out;
  }
}

}  // namespace
}  // namespace dodeca::exports_test
