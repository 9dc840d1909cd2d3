#include "dodeca/structure/load_cases.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::structure {

namespace {
/// Share of a module load carried by each of its vertex joints.
constexpr double kShare = 1.0 / geometry::kNumVertices;
}  // namespace

const char* to_string(LoadCase c) noexcept {
  switch (c) {
    case LoadCase::kHover: return "hover";
    case LoadCase::kFullThrust: return "full-thrust";
  }
  return "unknown";
}

std::string BucklingOptions::validate() const {
  if (!(effective_length_factor > 0.0 && std::isfinite(effective_length_factor))) {
    std::ostringstream os;
    os << "buckling.effective_length_factor: must be finite and > 0, got " << effective_length_factor;
    return os.str();
  }
  return {};
}

VectorX module_joint_loads(const Configuration& config, const Frame& frame, const VectorX& u) {
  const int n = config.size();
  if (static_cast<int>(frame.module_joints.size()) != n)
    throw InputError("load case: the frame has " + std::to_string(frame.module_joints.size()) +
                     " modules, the configuration " + std::to_string(n));
  if (u.size() != n)
    throw InputError("load case: u has " + std::to_string(u.size()) + " entries, the configuration " +
                     std::to_string(n) + " modules");
  const ModuleParams& mp = config.params();
  const double k_th = mp.thrust_coefficient_n, k_to = mp.torque_coefficient_nm;
  VectorX P = VectorX::Zero(6 * frame.num_joints());
  for (int i = 0; i < n; ++i) {
    const Vector3 f = k_th * u(i) * config.rotor(i) - mp.mass_kg * kGravity * Vector3::UnitZ();
    const Vector3 t = k_to * config.spin(i) * u(i) * config.rotor(i);
    for (int j : frame.module_joints[static_cast<std::size_t>(i)]) {
      P.segment<3>(6 * j) += kShare * f;
      P.segment<3>(6 * j + 3) += kShare * t;
    }
  }
  return P;
}

LoadCaseResult evaluate_load_case(const Configuration& config, const FrameAnalysis& fa, LoadCase which,
                                  const BucklingOptions& buckling) {
  if (auto why = buckling.validate(); !why.empty()) throw InputError(why);
  const Frame& frame = fa.frame();
  const int n = config.size();
  if (static_cast<int>(frame.module_joints.size()) != n)
    throw InputError("load case: the frame has " + std::to_string(frame.module_joints.size()) +
                     " modules, the configuration " + std::to_string(n));
  const ModuleParams& mp = config.params();
  const double k_th = mp.thrust_coefficient_n, k_to = mp.torque_coefficient_nm;
  LoadCaseResult r;
  r.name = to_string(which);
  // Control inputs.
  if (which == LoadCase::kHover) {
    // u^h = M_tt⁺ t^h (eq. 10) with M_tt of Fact II.6 (same columns as dynamics/vehicle_model).
    ActuationMatrix M(6, n);
    for (int i = 0; i < n; ++i) {
      M.block<3, 1>(0, i) = k_th * config.rotor(i);
      M.block<3, 1>(3, i) = k_to * config.spin(i) * config.rotor(i) + k_th * config.position_m(i).cross(config.rotor(i));
    }
    Wrench th = Wrench::Zero();
    th(kFz) = n * mp.mass_kg * kGravity;
    Eigen::JacobiSVD<MatrixX> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(tol::kRankRelative);
    r.control_input = svd.solve(th);
  } else {
    r.control_input = VectorX::Constant(n, mp.u_max);
  }
  // Joint loads (module loads in 20 equal shares) and lumped masses.
  const int nj = frame.num_joints();
  const VectorX P = module_joint_loads(config, frame, r.control_input);
  VectorX mass = VectorX::Zero(nj);
  for (int i = 0; i < n; ++i)
    for (int j : frame.module_joints[static_cast<std::size_t>(i)]) mass(j) += kShare * mp.mass_kg;
  // Inertia relief with raw rigid modes Φ about the joint centroid.
  Vector3 c = Vector3::Zero();
  for (int j = 0; j < nj; ++j) c += joint_m(frame, j);
  c /= nj;
  MatrixX Phi = MatrixX::Zero(6 * nj, 6);
  for (int j = 0; j < nj; ++j) {
    const Vector3 d = joint_m(frame, j) - c;
    for (int k = 0; k < 3; ++k) {
      Phi(6 * j + k, k) = 1.0;
      Phi.block<3, 1>(6 * j, 3 + k) = Vector3::Unit(k).cross(d);
      Phi(6 * j + 3 + k, 3 + k) = 1.0;
    }
  }
  MatrixX MPhi = Phi;  // M Φ with M = lumped translational masses
  for (int j = 0; j < nj; ++j) {
    MPhi.middleRows(6 * j, 3) *= mass(j);
    MPhi.middleRows(6 * j + 3, 3).setZero();
  }
  const Matrix6 rigid_mass = Phi.transpose() * MPhi;
  r.rigid_acceleration = rigid_mass.ldlt().solve(Phi.transpose() * P);
  r.load = P - MPhi * r.rigid_acceleration;
  // Response.
  const MatrixX v = fa.displacements(r.load);
  const MatrixX s = fa.translations(v);
  r.displacement = Eigen::Map<const MatrixX>(s.data(), 3, nj);
  r.axial_load = fa.axial_loads(v).col(0);
  r.max_displacement_m = r.displacement.colwise().norm().maxCoeff();
  Eigen::Index imin = 0, imax = 0;
  const double nmin = r.axial_load.minCoeff(&imin);
  const double nmax = r.axial_load.maxCoeff(&imax);
  r.max_compression_n = std::max(0.0, -nmin);
  r.max_tension_n = std::max(0.0, nmax);
  r.most_compressed_member = nmin < 0.0 ? static_cast<int>(imin) : -1;
  // Euler buckling, member by member (lengths are equal in a configuration frame, not in general).
  const BeamSection& sec = fa.section();
  r.min_buckling_safety = std::numeric_limits<double>::infinity();
  for (int i = 0; i < frame.num_members(); ++i) {
    const double L = buckling.effective_length_factor * frame.member_length(i) * frame.length_unit_m;
    const double pcr = std::numbers::pi * std::numbers::pi * sec.youngs_modulus_pa * std::min(sec.moment_y_m4, sec.moment_z_m4) / (L * L);
    if (i == 0) r.euler_critical_load_n = pcr;
    const double N = r.axial_load(i);
    if (N < 0.0 && pcr / -N < r.min_buckling_safety) {
      r.min_buckling_safety = pcr / -N;
      r.critical_member = i;
    }
  }
  return r;
}

}  // namespace dodeca::structure
