#pragma once
/// @file Sparse assembly of the elastic stiffness K_κ (eq. 20), the member stiffness K^mb_κ
/// (eq. 25), the consistent mass matrix, and the rigid-body modes spanning null(K_κ) (eq. 21).
///
/// DOF numbering: joint j owns DOFs 6j .. 6j+5 = [s_x, s_y, s_z, r_x, r_y, r_z] (eq. 19).
/// Member i owns rows 6i .. 6i+5 of K^mb = its load vector l_i (eq. 24, see beam_element.hpp).
/// All matrices are in SI units when the frame is in metres (the frame's coordinates are scaled by
/// frame.length_unit_m before any element matrix is computed).

#include <Eigen/SparseCore>

#include "dodeca/structure/beam_element.hpp"
#include "dodeca/structure/frame.hpp"

namespace dodeca::structure {

/// Column-major sparse matrix used for K, K^mb and M.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Joint position j in metres.
[[nodiscard]] Vector3 joint_m(const Frame& frame, int j);

/// K_κ ∈ R^{6n^jt × 6n^jt} (eq. 20), symmetric PSD, both triangles stored.
[[nodiscard]] SparseMatrix assemble_stiffness(const Frame& frame, const BeamSection& section);

/// K^mb_κ ∈ R^{6n^mb × 6n^jt} (eq. 25): F = K^mb v.
[[nodiscard]] SparseMatrix assemble_member_stiffness(const Frame& frame, const BeamSection& section);

/// Axial rows of K^mb only (n^mb × 6n^jt): row i = M_i^ax K^mb (eqs. 29–30). Each row has 6 non-zeros
/// (the axial load depends only on the end translations along the member axis).
[[nodiscard]] SparseMatrix assemble_axial_rows(const Frame& frame, const BeamSection& section);

/// Consistent mass matrix (6n^jt × 6n^jt) of the members, plus optional lumped point masses
/// `joint_masses_kg` (size n^jt or empty) added to the translational DOFs.
[[nodiscard]] SparseMatrix assemble_mass(const Frame& frame, const BeamSection& section,
                                         const VectorX& joint_masses_kg = VectorX());

/// Orthonormal basis B (6n^jt × 6) of the rigid-body displacements, eq. (21): column k < 3 is a
/// translation along axis k, column 3 + k an infinitesimal rotation about axis k through the
/// joint centroid (s_j = e_k × (j_j − c), r_j = e_k), in metres and radians; orthonormalised.
/// null(K_κ) = range(B) for a connected frame, and Π = B Bᵀ is the orthogonal projector on it.
[[nodiscard]] MatrixX rigid_body_modes(const Frame& frame);

/// M^tr ∈ R^{3n^jt × 6n^jt} (eq. 27) and the rotational analogue M^rot (rows r_j), as DOF index
/// lists: translational DOFs 6j+k and rotational 6j+3+k, j-major.
[[nodiscard]] std::vector<int> translational_dofs(int num_joints);
[[nodiscard]] std::vector<int> rotational_dofs(int num_joints);

}  // namespace dodeca::structure
