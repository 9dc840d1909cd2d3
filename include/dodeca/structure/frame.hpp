#pragma once
/// @file The space frame F_κ = (J_κ, E_κ) of a configuration (Definitions IV.1–IV.3).
///
/// Joints are the union of the module vertices p_i + g, g ∈ V^D (Definition IV.1), coincident
/// ones merged (two connected modules share exactly the joints g and h of their connection,
/// docs/notation.md); members are the 30 edges E^D of every module (Definition IV.2), so n^mb = 30 n.
/// A module's vertex set does not depend on its rotor orientation (S^D maps V^D to itself), so
/// the frame depends only on the module positions.

#include <array>
#include <string>
#include <vector>

#include "dodeca/types.hpp"

namespace dodeca {
class Configuration;
}

namespace dodeca::structure {

/// A space frame. Invariant after `validate_frame`: every member joins two distinct joints,
/// no two joints coincide, the joint/member graph is connected.
struct Frame {
  /// J_κ: joint positions (body frame). Unit: `length_unit_m` metres per coordinate unit.
  std::vector<Vector3> joints;
  /// E_κ: (e⁻, e⁺) joint indices of each member (eq. 17).
  std::vector<std::array<int, 2>> members;
  /// Module index of each member (-1 for hand-made frames).
  std::vector<int> member_module;
  /// For configuration frames: joint index of vertex g of module i, module_joints[i][g].
  std::vector<std::array<int, 20>> module_joints;
  /// Metres per coordinate unit of `joints` (1 for frames in metres).
  double length_unit_m = 1.0;

  [[nodiscard]] int num_joints() const noexcept { return static_cast<int>(joints.size()); }
  [[nodiscard]] int num_members() const noexcept { return static_cast<int>(members.size()); }
  /// Length of member i (coordinate units).
  [[nodiscard]] double member_length(int i) const;
};

/// Options of `build_frame`.
struct FrameOptions {
  /// Two module vertices closer than this (inradius units) are one joint. Distinct vertices of a
  /// configuration are at least one edge (0.898) apart, round-off is ~1e-15: any value in between works.
  double merge_tolerance = 1e-6;
  /// Length unit of the frame in metres; 0 = the module inradius in metres (SI frame, docs/module_model.md).
  /// 1 would give a frame in inradius units (only used to study the unit dependence of σ1, σ2).
  double length_unit_m = 0.0;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Builds F_κ (Definitions IV.1–IV.3): joints merged with a spatial hash (cells of 16 × the merge
/// tolerance, neighbouring cells searched), joints numbered in order of first appearance (module
/// 0's vertices first, in V^D order), members module by module in E^D order.
/// @throws InputError for invalid options.
[[nodiscard]] Frame build_frame(const Configuration& config, const FrameOptions& options = {});

/// Connected components of the joint graph (lists of joint indices, ascending).
[[nodiscard]] std::vector<std::vector<int>> frame_components(const Frame& frame);

/// Checks the frame invariant. @throws InputError with a precise message: joint index out of
/// range, a member joining a joint to itself, zero-length member, non-finite joint, coincident
/// joints, or a disconnected frame (listing the components' sizes and a joint of each).
void validate_frame(const Frame& frame, double coincidence_tolerance);

}  // namespace dodeca::structure
