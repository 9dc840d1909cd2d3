#include "dodeca/structure/stiffness.hpp"

#include <Eigen/QR>
#include <vector>

#include "dodeca/status.hpp"

namespace dodeca::structure {

namespace {

using Triplet = Eigen::Triplet<double, int>;

/// Global DOF index of local element DOF k (0..11) of member (a, b).
int element_dof(const std::array<int, 2>& m, int k) { return 6 * m[static_cast<std::size_t>(k / 6)] + k % 6; }

}  // namespace

Vector3 joint_m(const Frame& frame, int j) { return frame.joints.at(static_cast<std::size_t>(j)) * frame.length_unit_m; }

SparseMatrix assemble_stiffness(const Frame& frame, const BeamSection& section) {
  if (auto why = section.validate(); !why.empty()) throw InputError(why);
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(frame.num_members()) * 144);
  for (const auto& m : frame.members) {
    const BeamMatrix K = global_beam_stiffness(section, joint_m(frame, m[0]), joint_m(frame, m[1]));
    for (int c = 0; c < 12; ++c)
      for (int r = 0; r < 12; ++r)
        if (K(r, c) != 0.0) trip.emplace_back(element_dof(m, r), element_dof(m, c), K(r, c));
  }
  const int n = 6 * frame.num_joints();
  SparseMatrix K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
  return K;
}

SparseMatrix assemble_member_stiffness(const Frame& frame, const BeamSection& section) {
  if (auto why = section.validate(); !why.empty()) throw InputError(why);
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(frame.num_members()) * 72);
  for (int i = 0; i < frame.num_members(); ++i) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    const MemberLoadMatrix Kl = member_load_matrix(section, joint_m(frame, m[0]), joint_m(frame, m[1]));
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 12; ++c)
        if (Kl(r, c) != 0.0) trip.emplace_back(6 * i + r, element_dof(m, c), Kl(r, c));
  }
  SparseMatrix Kmb(6 * frame.num_members(), 6 * frame.num_joints());
  Kmb.setFromTriplets(trip.begin(), trip.end());
  Kmb.makeCompressed();
  return Kmb;
}

SparseMatrix assemble_axial_rows(const Frame& frame, const BeamSection& section) {
  if (auto why = section.validate(); !why.empty()) throw InputError(why);
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(frame.num_members()) * 6);
  for (int i = 0; i < frame.num_members(); ++i) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    const Vector3 a = joint_m(frame, m[0]);
    const Vector3 b = joint_m(frame, m[1]);
    const double L = (b - a).norm();
    const Vector3 x = (b - a) / L;
    const double EA_L = section.youngs_modulus_pa * section.area_m2 / L;
    // Row 0 of the member load matrix: N = EA/L · x̂ · (s_b − s_a) (eq. 29 with the convention of
    // beam_element.hpp); written directly so the row has exactly 6 non-zeros.
    for (int k = 0; k < 3; ++k) {
      trip.emplace_back(i, 6 * m[0] + k, -EA_L * x[k]);
      trip.emplace_back(i, 6 * m[1] + k, EA_L * x[k]);
    }
  }
  SparseMatrix A(frame.num_members(), 6 * frame.num_joints());
  A.setFromTriplets(trip.begin(), trip.end());
  A.makeCompressed();
  return A;
}

SparseMatrix assemble_mass(const Frame& frame, const BeamSection& section, const VectorX& joint_masses_kg) {
  if (auto why = section.validate(); !why.empty()) throw InputError(why);
  if (joint_masses_kg.size() != 0 && joint_masses_kg.size() != frame.num_joints())
    throw InputError("joint_masses_kg: expected size " + std::to_string(frame.num_joints()) + " or 0, got " +
                     std::to_string(joint_masses_kg.size()));
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(frame.num_members()) * 144 + static_cast<std::size_t>(joint_masses_kg.size()) * 3);
  for (const auto& m : frame.members) {
    const BeamMatrix M = global_beam_mass(section, joint_m(frame, m[0]), joint_m(frame, m[1]));
    for (int c = 0; c < 12; ++c)
      for (int r = 0; r < 12; ++r)
        if (M(r, c) != 0.0) trip.emplace_back(element_dof(m, r), element_dof(m, c), M(r, c));
  }
  for (int j = 0; j < joint_masses_kg.size(); ++j)
    for (int k = 0; k < 3; ++k) trip.emplace_back(6 * j + k, 6 * j + k, joint_masses_kg[j]);
  const int n = 6 * frame.num_joints();
  SparseMatrix M(n, n);
  M.setFromTriplets(trip.begin(), trip.end());
  M.makeCompressed();
  return M;
}

MatrixX rigid_body_modes(const Frame& frame) {
  const int n = frame.num_joints();
  Vector3 c = Vector3::Zero();
  for (int j = 0; j < n; ++j) c += joint_m(frame, j);
  c /= static_cast<double>(n);
  MatrixX B = MatrixX::Zero(6 * n, 6);
  for (int j = 0; j < n; ++j) {
    const Vector3 d = joint_m(frame, j) - c;
    for (int k = 0; k < 3; ++k) {
      B(6 * j + k, k) = 1.0;
      const Vector3 s = Vector3::Unit(k).cross(d);
      B.block<3, 1>(6 * j, 3 + k) = s;
      B(6 * j + 3 + k, 3 + k) = 1.0;
    }
  }
  // Orthonormalise (thin Q of a Householder QR; B has full column rank 6 for n ≥ 1).
  Eigen::HouseholderQR<MatrixX> qr(B);
  MatrixX Q = qr.householderQ() * MatrixX::Identity(6 * n, 6);
  return Q;
}

std::vector<int> translational_dofs(int num_joints) {
  std::vector<int> d;
  d.reserve(static_cast<std::size_t>(3 * num_joints));
  for (int j = 0; j < num_joints; ++j)
    for (int k = 0; k < 3; ++k) d.push_back(6 * j + k);
  return d;
}

std::vector<int> rotational_dofs(int num_joints) {
  std::vector<int> d;
  d.reserve(static_cast<std::size_t>(3 * num_joints));
  for (int j = 0; j < num_joints; ++j)
    for (int k = 0; k < 3; ++k) d.push_back(6 * j + 3 + k);
  return d;
}

}  // namespace dodeca::structure
