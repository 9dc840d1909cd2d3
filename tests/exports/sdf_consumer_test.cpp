// The SDF export read back by libsdformat 12 (sdf::Root::Load of the written file, poses resolved
// by its own frame graph) and checked by `ign sdf -k`: mass, centre of mass, inertia, rotor
// positions, directions, spins and M_tt rebuilt from the links, joints and motor plugins, and the
// rotors compared with the px4-params export (the order PX4 drives them in).

#include <sdf/Joint.hh>
#include <sdf/JointAxis.hh>
#include <sdf/Link.hh>
#include <sdf/Model.hh>
#include <sdf/Root.hh>

#include <map>
#include <regex>

#include "dodeca/io/exports.hpp"
#include "dodeca/io/sdf.hpp"
#include "dodeca/sim/rigid_body.hpp"
#include "export_cases.hpp"

namespace dodeca::exports_test {
namespace {

Vector3 vec(const ignition::math::Vector3d& v) { return {v.X(), v.Y(), v.Z()}; }
Eigen::Quaterniond quat(const ignition::math::Quaterniond& q) { return {q.W(), q.X(), q.Y(), q.Z()}; }

struct Plugin {
  std::string joint, link, direction;
  double motor_constant = 0.0, moment_constant = 0.0, max_rot_velocity = 0.0;
};

/// The text of a plugin's child element, "" if it has none.
std::string child(const sdf::ElementPtr& e, const std::string& name) {
  return e->HasElement(name) ? e->GetElement(name)->GetValue()->GetAsString() : "";
}

/// PX4's rotor geometry from the px4-params text: CA_ROTORn_{PX,PY,PZ,AX,AY,AZ,CT,KM} (FRD).
std::map<std::string, double> px4_values(const std::string& text) {
  std::map<std::string, double> v;
  const std::regex line(R"(param set-default (CA_ROTOR\d+_[A-Z]+) (\S+))");
  for (std::sregex_iterator it(text.begin(), text.end(), line), end; it != end; ++it) v[(*it)[1]] = std::stod((*it)[2]);
  return v;
}

void check_case(const Configuration& c) {
  SCOPED_TRACE(c.name());
  const TempFile file(c.name() + ".sdf", io::sdf(c, sim::kDefaultMotorTimeConstant));
  sdf::Root root;
  const sdf::Errors errors = root.Load(file.path());
  ASSERT_TRUE(errors.empty()) << errors.front().Message();
  const sdf::Model* model = root.Model();
  ASSERT_NE(model, nullptr);
  const int n = c.size();
  ASSERT_EQ(model->LinkCount(), static_cast<std::size_t>(n + 1));
  ASSERT_EQ(model->JointCount(), static_cast<std::size_t>(n));

  std::vector<Part> parts;
  std::map<std::string, std::pair<Vector3, Eigen::Quaterniond>> link_pose;
  for (std::size_t k = 0; k < model->LinkCount(); ++k) {
    const sdf::Link* link = model->LinkByIndex(k);
    ignition::math::Pose3d pose;
    ASSERT_TRUE(link->SemanticPose().Resolve(pose, "base_link").empty()) << link->Name();
    const Eigen::Quaterniond R = quat(pose.Rot());
    const Vector3 t = vec(pose.Pos());
    link_pose[link->Name()] = {t, R};
    const auto& in = link->Inertial();
    const Eigen::Quaterniond Ri = R * quat(in.Pose().Rot());
    Matrix3 J;
    const auto moi = in.MassMatrix().Moi();
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) J(r, q) = moi(r, q);
    parts.push_back({in.MassMatrix().Mass(), t + R * vec(in.Pose().Pos()),
                     Ri.toRotationMatrix() * J * Ri.toRotationMatrix().transpose()});
  }
  const Part total = combine(parts);
  EXPECT_LT(std::abs(total.mass - vehicle_mass(c)) / vehicle_mass(c), kRebuilt);
  EXPECT_LT(total.com.norm(), kRebuilt * c.params().inradius_m);
  EXPECT_LT(rel(total.inertia, vehicle_inertia(c)), kRebuilt);

  std::map<int, Plugin> plugins;
  for (sdf::ElementPtr e = model->Element()->GetElementImpl("plugin"); e; e = e->GetNextElement("plugin")) {
    ASSERT_EQ(e->GetAttribute("filename")->GetAsString(), "gz-sim-multicopter-motor-model-system");
    const int number = std::stoi(child(e, "motorNumber"));
    EXPECT_EQ(plugins.count(number), 0u) << "motorNumber " << number << " twice";
    plugins[number] = {child(e, "jointName"), child(e, "linkName"), child(e, "turningDirection"),
                       std::stod(child(e, "motorConstant")), std::stod(child(e, "momentConstant")),
                       std::stod(child(e, "maxRotVelocity"))};
  }
  ASSERT_EQ(plugins.size(), static_cast<std::size_t>(n));

  const auto px4 = px4_values(io::px4_params(c));
  std::vector<Vector3> p(static_cast<std::size_t>(n)), eta(p);
  std::vector<double> spin(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Plugin& pl = plugins.at(i);
    const sdf::Joint* joint = model->JointByName(pl.joint);
    ASSERT_NE(joint, nullptr) << pl.joint;
    EXPECT_EQ(joint->Type(), sdf::JointType::REVOLUTE);
    EXPECT_EQ(joint->ChildLinkName(), pl.link);
    ignition::math::Vector3d axis;
    ASSERT_TRUE(joint->Axis(0)->ResolveXyz(axis, "base_link").empty());
    const auto& [t, R] = link_pose.at(pl.link);
    const auto k = static_cast<std::size_t>(i);
    p[k] = t;
    eta[k] = R * Vector3::UnitZ();  // the plugin pushes along its link's z
    EXPECT_LT((vec(axis) - eta[k]).norm(), kRebuilt) << "joint axis of rotor " << i;
    ASSERT_TRUE(pl.direction == "cw" || pl.direction == "ccw");
    spin[k] = pl.direction == "cw" ? 1.0 : -1.0;
    EXPECT_LT((p[k] - c.position_m(i)).norm(), kRebuilt) << "rotor " << i;
    EXPECT_LT((eta[k] - c.rotor(i)).norm(), kRebuilt) << "rotor " << i;
    EXPECT_EQ(spin[k], c.spin(i)) << "rotor " << i;
    // The same rotor i in PX4's parameters (FRD, printed to 1e-6).
    const std::string r = "CA_ROTOR" + std::to_string(i) + "_";
    EXPECT_LT((io::body_to_frd(p[k]) - Vector3(px4.at(r + "PX"), px4.at(r + "PY"), px4.at(r + "PZ"))).norm(), 1e-6);
    EXPECT_LT((io::body_to_frd(eta[k]) - Vector3(px4.at(r + "AX"), px4.at(r + "AY"), px4.at(r + "AZ"))).norm(), 1e-5);
    EXPECT_NEAR(px4.at(r + "KM"), -spin[k] * pl.moment_constant, 1e-6);  // PX4: + for CCW
  }
  // Thrust = motorConstant ω² at ω = maxRotVelocity √(u / u_max); torque = momentConstant · thrust.
  const Plugin& pl = plugins.at(0);
  const double k_th = pl.motor_constant * pl.max_rot_velocity * pl.max_rot_velocity / c.params().u_max;
  EXPECT_LT(rel(actuation_from_rotors(p, eta, spin, k_th, pl.moment_constant * k_th), actuation_matrix(c)), kRebuilt);
}

TEST(SdfConsumers, LibsdformatRebuildsTheModelAndMatchesPx4) {
  for (const Configuration& c : all_cases()) check_case(c);
}

TEST(SdfConsumers, IgnSdfChecksIt) {
  for (const char* name : {"quadrotor", "omni-12", "tetra-hexadeca"}) {
    const TempFile f(std::string(name) + ".sdf", io::sdf(builtin(name), sim::kDefaultMotorTimeConstant));
    std::string out;
    EXPECT_EQ(run("ign sdf -k " + f.path(), &out), 0) << out;
    EXPECT_NE(out.find("Valid."), std::string::npos) << out;
  }
}

TEST(SdfConsumers, LibsdformatRejectionIsReported) {
  try {
    (void)io::parse_sdf("<sdf version=\"1.9\"><model name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\">"
                        "<parent>a</parent><child>missing</child></joint></model></sdf>");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("sdf: libsdformat rejected the document:", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace dodeca::exports_test
