#include "dodeca/io/sdf.hpp"

#include <sdf/Joint.hh>
#include <sdf/Link.hh>
#include <sdf/Model.hh>
#include <sdf/Root.hh>

#include <sstream>

#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/simulator_parts.hpp"
#include "dodeca/status.hpp"
#include "xml_number.hpp"

namespace dodeca::io {
namespace {

using xml::num;
using xml::vec;

/// The name of Gazebo's multicopter motor system (gz-sim 7+; PX4's gz models use it).
constexpr const char* kMotorPluginFile = "gz-sim-multicopter-motor-model-system";
constexpr const char* kMotorPluginName = "gz::sim::systems::MulticopterMotorModel";
/// Gazebo spins the joint this many times slower than the rotor it models (its default).
constexpr int kRotorVelocitySlowdownSim = 10;

std::string pose(const Vector3& p, const Matrix3& R) { return vec(p) + " " + vec(fixed_axis_rpy(R)); }

}  // namespace

std::string sdf(const Configuration& c, double motor_time_constant_s) {
  const int n = c.size();
  const ModuleParams& p = c.params();
  const SpinningRotorSplit split = spinning_rotor_split(c);
  // The frame's inertia in its principal frame: readers add no eigen-solver error.
  const PrincipalInertia J = principal_inertia(split.frame_inertia_kgm2);
  const RotorSpeedModel motor = rotor_speed_model(p);
  const std::string name = xml::escape(c.name());
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<!-- Dodecacopter configuration '" << xml::comment_text(c.name()) << "' (dodeca export --format sdf): " << n
    << " modules, " << num(vehicle_mass(c)) << " kg.\n"
    << "     base_link at the centre of mass (x forward, y left, z up) carries the frames; rotor_i is module i's\n"
    << "     propeller on rotor_i_joint about its rotor axis, driven by motor plugin motorNumber i. Motor command:\n"
    << "     omega = " << num(motor.unit_input_rot_velocity_radps) << " sqrt(u) rad/s for dodeca's input u. -->\n"
    << "<sdf version=\"1.9\">\n"
    << "  <model name=\"" << name << "\">\n"
    << "    <pose>0 0 " << num(start_height_m(c)) << " 0 0 0</pose>\n"
    << "    <static>false</static>\n"
    << "    <self_collide>false</self_collide>\n"
    << "    <link name=\"base_link\">\n"
    << "      <inertial>\n"
    << "        <pose>" << pose(Vector3::Zero(), J.frame) << "</pose>\n"
    << "        <mass>" << num(split.frame_mass_kg) << "</mass>\n"
    << "        <inertia><ixx>" << num(J.moments.x()) << "</ixx><iyy>" << num(J.moments.y()) << "</iyy><izz>"
    << num(J.moments.z()) << "</izz></inertia>\n"
    << "      </inertial>\n";
  for (int i = 0; i < n; ++i) {
    const std::string pos = vec(c.position_m(i)) + " 0 0 0";
    s << "      <visual name=\"module_" << i << "\"><pose>" << pos << "</pose><geometry><sphere><radius>"
      << num(p.inradius_m) << "</radius></sphere></geometry>"
      << "<material><ambient>0.3 0.3 0.3 0.4</ambient><diffuse>0.3 0.3 0.3 0.4</diffuse></material><transparency>0.6</transparency></visual>\n"
      << "      <collision name=\"module_" << i << "_collision\"><pose>" << pos << "</pose><geometry><sphere><radius>"
      << num(p.inradius_m) << "</radius></sphere></geometry></collision>\n";
  }
  s << "    </link>\n";
  const Vector3& Jd = split.propeller.principal_inertia_kgm2;
  for (int i = 0; i < n; ++i) {
    const std::string r = "rotor_" + std::to_string(i);
    const bool cw = c.spin(i) > 0;
    s << "    <link name=\"" << r << "\">\n"
      << "      <pose relative_to=\"base_link\">" << pose(c.position_m(i), rotor_frame(c.rotor(i))) << "</pose>\n"
      << "      <inertial><mass>" << num(split.propeller.mass_kg) << "</mass><inertia><ixx>" << num(Jd.x())
      << "</ixx><iyy>" << num(Jd.y()) << "</iyy><izz>" << num(Jd.z()) << "</izz></inertia></inertial>\n"
      << "      <visual name=\"" << r << "_disc\"><geometry><cylinder><radius>" << num(kPropellerRadius)
      << "</radius><length>" << num(kPropellerDiscThickness) << "</length></cylinder></geometry><material>"
      << (cw ? "<ambient>0.85 0.2 0.2 1</ambient><diffuse>0.85 0.2 0.2 1</diffuse>"
             : "<ambient>0.2 0.35 0.85 1</ambient><diffuse>0.2 0.35 0.85 1</diffuse>")
      << "</material></visual>\n"
      << "    </link>\n"
      << "    <joint name=\"" << r << "_joint\" type=\"revolute\">\n"
      << "      <parent>base_link</parent>\n"
      << "      <child>" << r << "</child>\n"
      << "      <axis><xyz>0 0 1</xyz><limit><lower>-1e+16</lower><upper>1e+16</upper></limit></axis>\n"
      << "    </joint>\n";
  }
  for (int i = 0; i < n; ++i) {
    const std::string r = "rotor_" + std::to_string(i);
    // Thrust = motorConstant ω² along the link's z, drag torque = momentConstant · thrust with
    // the turning direction's sign: exactly k_th u and ε k_to u (eq. 6). dodeca's model has no
    // rotor drag or rolling moment, so both coefficients are 0.
    s << "    <plugin filename=\"" << kMotorPluginFile << "\" name=\"" << kMotorPluginName << "\">\n"
      << "      <jointName>" << r << "_joint</jointName>\n"
      << "      <linkName>" << r << "</linkName>\n"
      << "      <turningDirection>" << (c.spin(i) > 0 ? "cw" : "ccw") << "</turningDirection>\n"
      << "      <timeConstantUp>" << num(motor_time_constant_s) << "</timeConstantUp>\n"
      << "      <timeConstantDown>" << num(motor_time_constant_s) << "</timeConstantDown>\n"
      << "      <maxRotVelocity>" << num(motor.max_rot_velocity_radps) << "</maxRotVelocity>\n"
      << "      <motorConstant>" << num(motor.motor_constant) << "</motorConstant>\n"
      << "      <momentConstant>" << num(motor.moment_constant) << "</momentConstant>\n"
      << "      <commandSubTopic>command/motor_speed</commandSubTopic>\n"
      << "      <motorNumber>" << i << "</motorNumber>\n"
      << "      <rotorDragCoefficient>0</rotorDragCoefficient>\n"
      << "      <rollingMomentCoefficient>0</rollingMomentCoefficient>\n"
      << "      <rotorVelocitySlowdownSim>" << kRotorVelocitySlowdownSim << "</rotorVelocitySlowdownSim>\n"
      << "      <motorType>velocity</motorType>\n"
      << "    </plugin>\n";
  }
  s << "  </model>\n"
    << "</sdf>\n";
  return s.str();
}

SdfSummary parse_sdf(const std::string& text) {
  sdf::Root root;
  const sdf::Errors errors = root.LoadSdfString(text);
  if (!errors.empty()) {
    std::string msg = "sdf: libsdformat rejected the document:";
    for (const sdf::Error& e : errors) msg += " " + e.Message() + ";";
    throw InputError(msg);
  }
  const sdf::Model* model = root.Model();
  if (!model) throw InputError("sdf: libsdformat found no model in the document");
  SdfSummary s;
  s.model = model->Name();
  s.links = static_cast<int>(model->LinkCount());
  s.joints = static_cast<int>(model->JointCount());
  for (std::size_t k = 0; k < model->LinkCount(); ++k) s.total_mass_kg += model->LinkByIndex(k)->Inertial().MassMatrix().Mass();
  for (sdf::ElementPtr e = model->Element()->GetElementImpl("plugin"); e; e = e->GetNextElement("plugin"))
    if (e->Get<std::string>("filename") == kMotorPluginFile) ++s.motor_plugins;
  return s;
}

}  // namespace dodeca::io
