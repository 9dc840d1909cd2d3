#include "dodeca/io/mjcf.hpp"

#include <sstream>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/io/simulator_parts.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/status.hpp"
#include "xml_number.hpp"

namespace dodeca::io {
namespace {

using xml::num;
using xml::vec;

/// Radius of the capsules drawn along the frame edges (the prototype's 10 mm tubes), m.
constexpr double kTubeRadius = 0.005;

/// An <inertial> at the body origin in the principal frame of J (quat w x y z, diaginertia).
std::string inertial(double mass, const Matrix3& J) {
  const PrincipalInertia p = principal_inertia(J);
  const Eigen::Quaterniond q(p.frame);
  return "<inertial pos=\"0 0 0\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z()) +
         "\" mass=\"" + num(mass) + "\" diaginertia=\"" + vec(p.moments) + "\"/>";
}

/// The rotor site and, in the exported form, the module's visual geoms, at `p` in the parent body.
void rotor_elements(std::ostringstream& s, const Configuration& c, int i, const Vector3& p, bool visuals,
                    const std::string& indent) {
  const std::string eta = vec(c.rotor(i));
  if (visuals) {
    const auto& D = geometry::dodecahedron();
    const double a = c.params().inradius_m;
    s << indent << "<geom class=\"hull\" pos=\"" << vec(p) << "\" size=\"" << num(a) << "\"/>\n";
    for (const auto& e : D.edges)
      s << indent << "<geom class=\"tube\" fromto=\"" << vec(p + a * D.vertices[static_cast<std::size_t>(e[0])]) << " "
        << vec(p + a * D.vertices[static_cast<std::size_t>(e[1])]) << "\"/>\n";
    s << indent << "<geom class=\"" << (c.spin(i) > 0 ? "rotor_cw" : "rotor_ccw") << "\" pos=\"" << vec(p)
      << "\" zaxis=\"" << eta << "\"/>\n";
  }
  s << indent << "<site name=\"rotor_" << i << "\" pos=\"" << vec(p) << "\" zaxis=\"" << eta << "\"/>\n";
}

}  // namespace

VectorX export_hover_input(const Configuration& c, std::string* warning) {
  const ModuleParams& p = c.params();
  const VectorX u = dynamics::pseudo_inverse(actuation_matrix(c)) * hover_wrench(c);
  if (u.minCoeff() >= p.u_min && u.maxCoeff() <= p.u_max) return u;
  const HoverFeasibility h = hover_feasibility(c);
  if (h.feasible) return h.u;
  if (warning)
    *warning = "'" + c.name() + "' cannot hover (" + h.message +
               "): the hover input written is the minimum-norm one clipped to [u_min, u_max]";
  return u.cwiseMax(p.u_min).cwiseMin(p.u_max);
}

std::string mjcf(const Configuration& c, const VectorX& hover_input, const MjcfOptions& o) {
  const int n = c.size();
  if (hover_input.size() != n)
    throw InputError("mjcf: hover input has " + std::to_string(hover_input.size()) + " entries, expected " +
                     std::to_string(n));
  const ModuleParams& p = c.params();
  const double z0 = start_height_m(c);
  std::ostringstream s;
  s << "<!-- Dodecacopter configuration '" << xml::comment_text(c.name()) << "' (dodeca export --format mjcf): "
    << n << " modules, " << num(vehicle_mass(c)) << " kg.\n"
    << "     Body `vehicle`: origin at the centre of mass, x forward, y left, z up. Actuator i = module i:\n"
    << "     ctrl = u_i in [u_min, u_max] (normalised squared rotor speed); thrust k_th u_i along the site z\n"
    << "     axis, drag torque spin_i k_to u_i (spin +1 CW, -1 CCW). Keyframe `hover` holds the hover input. -->\n"
    << "<mujoco model=\"" << xml::escape(c.name()) << "\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option gravity=\"0 0 " << num(-kGravity) << "\" timestep=\"" << num(o.timestep_s) << "\" integrator=\"RK4\"/>\n";
  if (o.modules_as_bodies) {
    // Visual geoms carry no mass (inertiafromgeom false) and do not collide; the hull spheres
    // collide with the scene (conaffinity 0: never with each other).
    s << "  <default>\n"
      << "    <default class=\"tube\"><geom type=\"capsule\" size=\"" << num(kTubeRadius)
      << "\" contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"0.25 0.25 0.25 1\"/></default>\n"
      << "    <default class=\"rotor_cw\"><geom type=\"cylinder\" size=\"" << num(kPropellerRadius) << " "
      << num(0.5 * kPropellerDiscThickness) << "\" contype=\"0\" conaffinity=\"0\" group=\"2\" rgba=\"0.85 0.2 0.2 0.6\"/></default>\n"
      << "    <default class=\"rotor_ccw\"><geom type=\"cylinder\" size=\"" << num(kPropellerRadius) << " "
      << num(0.5 * kPropellerDiscThickness) << "\" contype=\"0\" conaffinity=\"0\" group=\"2\" rgba=\"0.2 0.35 0.85 0.6\"/></default>\n"
      << "    <default class=\"hull\"><geom type=\"sphere\" contype=\"1\" conaffinity=\"0\" group=\"3\" rgba=\"0.5 0.5 0.5 0.15\"/></default>\n"
      << "  </default>\n";
  }
  s << "  <worldbody>\n"
    << "    <body name=\"vehicle\" pos=\"0 0 " << num(z0) << "\">\n"
    << "      <freejoint name=\"vehicle_free\"/>\n";
  if (!o.modules_as_bodies)
    s << "      " << inertial(vehicle_mass(c), vehicle_inertia(c)) << "\n";
  s << "      <site name=\"imu\" pos=\"0 0 0\"/>\n";
  for (int i = 0; i < n; ++i) {
    if (o.modules_as_bodies) {
      s << "      <body name=\"module_" << i << "\" pos=\"" << vec(c.position_m(i)) << "\">\n"
        << "        " << inertial(p.mass_kg, p.inertia_kgm2) << "\n";
      rotor_elements(s, c, i, Vector3::Zero(), true, "        ");
      s << "      </body>\n";
    } else {
      rotor_elements(s, c, i, c.position_m(i), false, "      ");
    }
  }
  s << "    </body>\n"
    << "  </worldbody>\n"
    << "  <actuator>\n";
  for (int i = 0; i < n; ++i)
    s << "    <general name=\"motor_" << i << "\" site=\"rotor_" << i << "\" gear=\"0 0 " << num(p.thrust_coefficient_n)
      << " 0 0 " << num(c.spin(i) * p.torque_coefficient_nm) << "\" ctrllimited=\"true\" ctrlrange=\"" << num(p.u_min)
      << " " << num(p.u_max) << "\"/>\n";
  s << "  </actuator>\n"
    << "  <sensor>\n"
    << "    <gyro name=\"gyro\" site=\"imu\"/>\n"
    << "    <accelerometer name=\"accelerometer\" site=\"imu\"/>\n"
    << "  </sensor>\n"
    << "  <keyframe>\n"
    << "    <key name=\"hover\" qpos=\"0 0 " << num(z0) << " 1 0 0 0\" ctrl=\"";
  for (int i = 0; i < n; ++i) s << (i ? " " : "") << num(hover_input(i));
  s << "\"/>\n"
    << "  </keyframe>\n"
    << "</mujoco>\n";
  return s.str();
}

}  // namespace dodeca::io
