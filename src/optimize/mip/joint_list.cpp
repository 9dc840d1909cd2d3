// The model's structural data (eqs. 41-42): the extended joint list J_V, the module stiffness
// k_D, the hover load, and K⁺c on J_V for a placement.
#include <Eigen/SparseCore>

#include <cmath>
#include <map>

#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "structural.hpp"
#include "dodeca/structure/beam_element.hpp"
#include "dodeca/structure/compliance_solver.hpp"
#include "dodeca/structure/frame.hpp"
#include "dodeca/structure/stiffness.hpp"

namespace dodeca::optimize {

namespace {
/// Entries of k_D below this times its largest are round-off (the smallest genuine ones, the
/// rotational terms, are ~1e-6 of the largest).
constexpr double kStiffnessRoundoff = 1e-12;
using mip::kJointDofs;
using mip::kModuleDofs;
}  // namespace

ExtendedJointList extended_joint_list(const std::vector<LatticePoint>& sites, const ModuleParams& params) {
  const auto& D = geometry::dodecahedron();
  const double merge = structure::FrameOptions{}.merge_tolerance;  // inradius units, as build_frame
  ExtendedJointList ext;
  std::vector<Vector3> pts;  // inradius units
  std::map<std::array<long long, 3>, std::vector<int>> cells;
  auto cell = [&](const Vector3& p) {
    return std::array<long long, 3>{std::llround(p.x() / merge), std::llround(p.y() / merge), std::llround(p.z() / merge)};
  };
  for (const auto& site : sites) {
    std::array<int, geometry::kNumVertices> J{};
    const Vector3 centre = geometry::lattice_to_body(site);
    for (int g = 0; g < geometry::kNumVertices; ++g) {
      const Vector3 p = centre + D.vertices[static_cast<std::size_t>(g)];
      const auto c = cell(p);
      int idx = -1;
      for (long long dx = -1; dx <= 1 && idx < 0; ++dx)
        for (long long dy = -1; dy <= 1 && idx < 0; ++dy)
          for (long long dz = -1; dz <= 1 && idx < 0; ++dz) {
            const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == cells.end()) continue;
            for (int q : it->second)
              if ((pts[static_cast<std::size_t>(q)] - p).norm() <= merge) idx = q;
          }
      if (idx < 0) {
        idx = static_cast<int>(pts.size());
        pts.push_back(p);
        cells[c].push_back(idx);
      }
      J[static_cast<std::size_t>(g)] = idx;
    }
    ext.site_joints.push_back(J);
  }
  for (const auto& p : pts) ext.joints_m.push_back(p * params.inradius_m);
  // k_D: the 30 members of one module (structure::global_beam_stiffness, metres), DOF 6g + c.
  const structure::BeamSection section = structure::tube_section(params.tube);
  ext.module_stiffness = MatrixX::Zero(kModuleDofs, kModuleDofs);
  for (const auto& e : D.edges) {
    const structure::BeamMatrix k = structure::global_beam_stiffness(
        section, D.vertices[static_cast<std::size_t>(e[0])] * params.inradius_m,
        D.vertices[static_cast<std::size_t>(e[1])] * params.inradius_m);
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        ext.module_stiffness(kJointDofs * e[static_cast<std::size_t>(r / 6)] + r % 6,
                             kJointDofs * e[static_cast<std::size_t>(c / 6)] + c % 6) += k(r, c);
  }
  // Entries at round-off level (Tᵀ k T of the rotated members leaves ~1e-16 relative residue where
  // the exact value is 0: 200 of 2344 non-zeros) are zeroed: they would enter the LP as
  // meaningless tiny coefficients.
  const double floor = kStiffnessRoundoff * ext.module_stiffness.cwiseAbs().maxCoeff();
  ext.module_stiffness = ext.module_stiffness.unaryExpr([floor](double v) { return std::abs(v) < floor ? 0.0 : v; });
  return ext;
}

Eigen::SparseMatrix<double> placed_stiffness(const ExtendedJointList& ext, const std::vector<int>& occupied_sites) {
  std::vector<Eigen::Triplet<double, int>> trip;
  for (int s : occupied_sites) {
    const auto& J = ext.site_joints.at(static_cast<std::size_t>(s));
    for (int a = 0; a < kModuleDofs; ++a)
      for (int b = 0; b < kModuleDofs; ++b)
        if (ext.module_stiffness(a, b) != 0.0)
          trip.emplace_back(kJointDofs * J[static_cast<std::size_t>(a / kJointDofs)] + a % kJointDofs,
                            kJointDofs * J[static_cast<std::size_t>(b / kJointDofs)] + b % kJointDofs,
                            ext.module_stiffness(a, b));
  }
  const auto n = static_cast<int>(kJointDofs * ext.joints_m.size());
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
  return K;
}

VectorX hover_load(const ExtendedJointList& ext, const std::vector<std::optional<ModuleSpec>>& placement,
                   const ModuleParams& params, double ubar) {
  if (placement.size() != ext.site_joints.size())
    throw InputError("placement: expected " + std::to_string(ext.site_joints.size()) + " sites, got " +
                     std::to_string(placement.size()));
  const auto& H = geometry::rotor_directions();
  VectorX c = VectorX::Zero(static_cast<Eigen::Index>(kJointDofs * ext.joints_m.size()));
  constexpr double share = 1.0 / geometry::kNumVertices;
  for (std::size_t s = 0; s < placement.size(); ++s) {
    if (!placement[s]) continue;
    const Vector3& eta = H.at(static_cast<std::size_t>(placement[s]->rotor)).eta;
    const Vector3 f = params.thrust_coefficient_n * ubar * eta - params.mass_kg * kGravity * Vector3::UnitZ();
    const Vector3 t = params.torque_coefficient_nm * spin_sign(placement[s]->spin) * ubar * eta;
    for (int j : ext.site_joints[s]) {
      c.segment<3>(kJointDofs * j) += share * f;
      c.segment<3>(kJointDofs * j + 3) += share * t;
    }
  }
  return c;
}

double uniform_hover_deflection(const std::vector<ModuleSpec>& modules, const ModuleParams& params) {
  return hover_deflection(modules, params, HoverMode::kUniform);
}

namespace mip {

VectorX model_displacement(const ExtendedJointList& ext, const std::vector<int>& occupied, const VectorX& c) {
  const auto nj = static_cast<int>(ext.joints_m.size());
  std::vector<int> local(static_cast<std::size_t>(nj), -1), global;
  for (int s : occupied)
    for (int j : ext.site_joints[static_cast<std::size_t>(s)])
      if (local[static_cast<std::size_t>(j)] < 0) {
        local[static_cast<std::size_t>(j)] = static_cast<int>(global.size());
        global.push_back(j);
      }
  const auto m = static_cast<int>(global.size());
  if (m < 2) return {};
  std::vector<Eigen::Triplet<double, int>> trip;
  const MatrixX& kD = ext.module_stiffness;
  for (int s : occupied) {
    const auto& J = ext.site_joints[static_cast<std::size_t>(s)];
    for (int a = 0; a < kModuleDofs; ++a)
      for (int b = 0; b < kModuleDofs; ++b)
        if (kD(a, b) != 0.0)
          trip.emplace_back(kJointDofs * local[static_cast<std::size_t>(J[static_cast<std::size_t>(a / kJointDofs)])] + a % kJointDofs,
                            kJointDofs * local[static_cast<std::size_t>(J[static_cast<std::size_t>(b / kJointDofs)])] + b % kJointDofs,
                            kD(a, b));
  }
  structure::SparseMatrix K(kJointDofs * m, kJointDofs * m);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
  structure::Frame f;  // joints only (metres), for the rigid modes
  f.length_unit_m = 1.0;
  for (int j : global) f.joints.push_back(ext.joints_m[static_cast<std::size_t>(j)]);
  const structure::CompliancePseudoInverse solver(K, structure::rigid_body_modes(f));
  if (!solver.ok()) return {};
  VectorX cl(kJointDofs * m);
  for (int i = 0; i < m; ++i) cl.segment<kJointDofs>(kJointDofs * i) = c.segment<kJointDofs>(kJointDofs * global[static_cast<std::size_t>(i)]);
  const VectorX v = solver.apply(cl);
  VectorX out = VectorX::Zero(kJointDofs * nj);
  for (int i = 0; i < m; ++i) out.segment<kJointDofs>(kJointDofs * global[static_cast<std::size_t>(i)]) = v.segment<kJointDofs>(kJointDofs * i);
  return out;
}

VectorX model_load(const Layout& L, const double* x) {
  const Structural& st = *L.st;
  VectorX c = VectorX::Zero(kJointDofs * st.nj);
  constexpr double share = 1.0 / geometry::kNumVertices;
  for (int s = 0; s < L.N; ++s) {
    Vector3 f = -st.weight * x[L.chi(s)] * Vector3::UnitZ(), t = Vector3::Zero();
    for (int k = 0; k < L.K; ++k) {
      f += st.k_th * x[L.w(s, k)] * st.eta[static_cast<std::size_t>(k)];
      t += st.k_to * st.eps[static_cast<std::size_t>(k)] * x[L.w(s, k)] * st.eta[static_cast<std::size_t>(k)];
    }
    for (int j : st.ext.site_joints[static_cast<std::size_t>(s)]) {
      c.segment<3>(kJointDofs * j) += share * f;
      c.segment<3>(kJointDofs * j + 3) += share * t;
    }
  }
  return c;
}

VectorX exact_w(const Layout& L, const double* x) {
  std::vector<int> occupied;
  for (int s = 0; s < L.N; ++s)
    if (x[L.chi(s)] >= kBinaryHalf) occupied.push_back(s);
  VectorX v = model_displacement(L.st->ext, occupied, model_load(L, x));
  if (v.size() > 0) v /= L.st->lambda;
  return v;
}

double structural_violation(const Layout& L, const double* x) {
  if (!L.st) return 0.0;
  const VectorX a = exact_w(L, x);
  return a.size() == 0 ? kInf : a.norm() - 1.0;
}

double placement_deflection(const ExtendedJointList& ext, const std::vector<std::optional<ModuleSpec>>& placement,
                            const ModuleParams& params) {
  const auto& H = geometry::rotor_directions();
  std::vector<int> occupied;
  double sum_z = 0.0;
  for (std::size_t s = 0; s < placement.size(); ++s)
    if (placement[s]) {
      occupied.push_back(static_cast<int>(s));
      sum_z += H.at(static_cast<std::size_t>(placement[s]->rotor)).eta.z();
    }
  if (!(sum_z > 0.0)) return std::nan("");
  const double ubar = static_cast<double>(occupied.size()) * params.mass_kg * kGravity / (params.thrust_coefficient_n * sum_z);
  const VectorX v = model_displacement(ext, occupied, hover_load(ext, placement, params, ubar));
  return v.size() ? v.norm() : std::nan("");
}

}  // namespace mip
}  // namespace dodeca::optimize
