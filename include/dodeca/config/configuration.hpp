#pragma once
/// @file A modular configuration κ (Definitions II.9–II.10).
///
/// Invariant of a constructed Configuration: every module sits on a distinct lattice point, its
/// rotor direction is one of H, and the modules form one connected component (valid, Definition
/// II.10). Body positions are centred (Σ p_i = 0) by the offset z (Definition II.9).

#include <optional>
#include <string>
#include <vector>

#include "dodeca/config/module_params.hpp"
#include "dodeca/types.hpp"

namespace dodeca {

/// One module of a configuration as given by the designer.
struct ModuleSpec {
  LatticePoint lattice{0, 0, 0};
  int rotor = 0;           ///< index into geometry::rotor_directions()
  Spin spin = Spin::kCW;
  bool operator==(const ModuleSpec&) const = default;
};

/// A validated configuration. Construct with `Configuration::create`.
class Configuration {
 public:
  /// Validates and centres. @throws InputError naming the module index and what is wrong:
  /// empty, odd parity, duplicate positions, unknown rotor index, disconnected (lists components).
  static Configuration create(std::string name, std::vector<ModuleSpec> modules, ModuleParams params);

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] int size() const noexcept { return static_cast<int>(modules_.size()); }
  [[nodiscard]] const std::vector<ModuleSpec>& modules() const noexcept { return modules_; }
  [[nodiscard]] const ModuleParams& params() const noexcept { return params_; }

  /// p_BM_i: centred body-frame position of module i, inradius units (Σ p_i = 0).
  [[nodiscard]] const Vector3& position(int i) const { return p_BM_.at(static_cast<std::size_t>(i)); }
  /// Centred position in metres (inradius units × params().inradius_m).
  [[nodiscard]] Vector3 position_m(int i) const { return position(i) * params_.inradius_m; }
  /// Rotor direction η_i (unit, body frame).
  [[nodiscard]] const Vector3& rotor(int i) const;
  [[nodiscard]] double spin(int i) const { return spin_sign(modules_.at(static_cast<std::size_t>(i)).spin); }
  /// Offset z of Definition II.9: p_i = lattice_to_body(lattice_i) + z (inradius units).
  [[nodiscard]] const Vector3& offset() const noexcept { return z_; }
  /// Layer index of module i, shifted so the lowest layer is 0.
  [[nodiscard]] int layer(int i) const;
  /// Number of distinct layers.
  [[nodiscard]] int num_layers() const noexcept { return num_layers_; }

  /// A copy with other module parameters (validated). @throws InputError.
  [[nodiscard]] Configuration with_params(ModuleParams params) const;
  /// A copy translated on the lattice by `d` (must have even parity).
  [[nodiscard]] Configuration translated(const LatticePoint& d) const;
  /// A copy rotated by the 120° rotation about +z (lattice and rotors rotated, spins kept).
  [[nodiscard]] Configuration rotated_120() const;
  /// A copy without module `i` (may throw InputError if the rest is disconnected).
  [[nodiscard]] Configuration without_module(int i) const;
  /// A copy with one more module, appended last (index size()). @throws InputError naming
  /// `modules[size()]` if the site is occupied, has odd parity or is not adjacent to the rest.
  [[nodiscard]] Configuration with_module(const ModuleSpec& module) const;

 private:
  Configuration() = default;
  std::string name_;
  std::vector<ModuleSpec> modules_;
  ModuleParams params_;
  std::vector<Vector3> p_BM_;
  Vector3 z_ = Vector3::Zero();
  int min_layer_ = 0;
  int num_layers_ = 0;
};

/// The free sites of `c`: every lattice point not occupied that is a neighbour of a module, so
/// that one more module there keeps the configuration valid (Definition II.10). Sorted
/// lexicographically, each listed once.
[[nodiscard]] std::vector<LatticePoint> free_sites(const Configuration& c);

/// Connected components of a set of lattice points (index lists), by neighbour adjacency.
[[nodiscard]] std::vector<std::vector<int>> connected_components(const std::vector<LatticePoint>& points);

}  // namespace dodeca
