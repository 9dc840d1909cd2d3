#pragma once
/// @file Shared vocabulary: fixed-size Eigen types and the actuation-vector layout.

#include <Eigen/Dense>
#include <array>
#include <cstddef>

namespace dodeca {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
/// Actuation vector t = [f_x f_y f_z tau_x tau_y tau_z] (Definition III.1: thrust first).
using Wrench = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
/// Actuation matrix M_tt, 6 x n (Definition III.1).
using ActuationMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;
/// Allocation matrix C, n x 6 (Definition III.4).
using AllocationMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;

/// Integer lattice coordinates (i, j, k) with i + j + k even (Fact II.4, docs/notation.md).
using LatticePoint = std::array<int, 3>;

/// Indices into an actuation vector.
enum WrenchAxis : int { kFx = 0, kFy = 1, kFz = 2, kTx = 3, kTy = 4, kTz = 5 };

/// Spin direction epsilon (Definition II.9): +1 clockwise, -1 counter-clockwise.
enum class Spin : int { kCW = 1, kCCW = -1 };

[[nodiscard]] constexpr double spin_sign(Spin s) noexcept { return static_cast<double>(static_cast<int>(s)); }

}  // namespace dodeca
