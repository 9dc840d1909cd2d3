#include "dodeca/config/module_params.hpp"

#include <cmath>
#include <sstream>

#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca {
namespace {

std::string positive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream s;
    s << field << ": must be a finite number > 0, got " << v;
    return s.str();
  }
  return {};
}

}  // namespace

std::string TubeParams::validate() const {
  for (auto [f, v] : {std::pair{"module.tube.outer_diameter_m", outer_diameter_m},
                      std::pair{"module.tube.wall_m", wall_m},
                      std::pair{"module.tube.youngs_modulus_pa", youngs_modulus_pa},
                      std::pair{"module.tube.shear_modulus_pa", shear_modulus_pa}}) {
    if (auto e = positive(f, v); !e.empty()) return e;
  }
  if (2.0 * wall_m > outer_diameter_m) {
    std::ostringstream s;
    s << "module.tube.wall_m: wall " << wall_m << " m exceeds the tube radius " << outer_diameter_m / 2 << " m";
    return s.str();
  }
  return {};
}

std::string ModuleParams::validate() const {
  for (auto [f, v] : {std::pair{"module.mass_kg", mass_kg}, std::pair{"module.inradius_m", inradius_m},
                      std::pair{"module.thrust_coefficient_n", thrust_coefficient_n}}) {
    if (auto e = positive(f, v); !e.empty()) return e;
  }
  if (!std::isfinite(torque_coefficient_nm) || torque_coefficient_nm < 0.0) {
    std::ostringstream s;
    s << "module.torque_coefficient_nm: must be a finite number >= 0, got " << torque_coefficient_nm;
    return s.str();
  }
  if (!std::isfinite(u_min) || !std::isfinite(u_max) || u_min < 0.0 || u_max <= u_min) {
    std::ostringstream s;
    s << "module.u_min/u_max: need 0 <= u_min < u_max (finite), got u_min = " << u_min << ", u_max = " << u_max;
    return s.str();
  }
  if (!inertia_kgm2.allFinite()) return "module.inertia_kgm2: contains a non-finite entry";
  if ((inertia_kgm2 - inertia_kgm2.transpose()).cwiseAbs().maxCoeff() > tol::kSymmetric * (1.0 + inertia_kgm2.norm()))
    return "module.inertia_kgm2: must be symmetric";
  Eigen::SelfAdjointEigenSolver<Matrix3> es(inertia_kgm2);
  if (es.eigenvalues().minCoeff() < 0.0) {
    std::ostringstream s;
    s << "module.inertia_kgm2: must be positive semi-definite, smallest eigenvalue " << es.eigenvalues().minCoeff();
    return s.str();
  }
  return tube.validate();
}

Matrix3 prototype_module_inertia() {
  // Documented estimate (docs/module_model.md): the 1.7 kg module as
  //  - 20 corner connectors of 25 g at the vertices (circumradius R_c),
  //  - 30 CFRP tubes of 10 g along the edges (thin rods, midpoints at the midradius),
  //  - 0.9 kg of motor, propeller, ESC, batteries and avionics as a solid sphere of radius 6 cm.
  // Every icosahedrally symmetric mass distribution has an isotropic inertia tensor, so the frame
  // terms are (2/3) m <|r|²>; the central mass is isotropic by assumption.
  const double a = 0.193;  // prototype inradius (m)
  const double Rc = geometry::kCircumradius * a;
  const double L = geometry::kEdgeLength * a;
  const double Rm2 = Rc * Rc - 0.25 * L * L;
  const double corners = (2.0 / 3.0) * (20 * 0.025) * Rc * Rc;
  const double tubes = (2.0 / 3.0) * (30 * 0.010) * (Rm2 + L * L / 12.0);
  const double core = 0.4 * 0.9 * 0.06 * 0.06;
  return Matrix3::Identity() * (corners + tubes + core);
}

ModuleParams module_preset(const std::string& name) {
  if (name == "prototype") {
    ModuleParams p;
    p.preset = "prototype";
    p.inertia_kgm2 = prototype_module_inertia();
    return p;
  }
  throw InputError("module.preset: unknown preset '" + name + "' (known: prototype)");
}

}  // namespace dodeca
