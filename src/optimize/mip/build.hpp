#pragma once
/// @file The whole mixed-integer model: its data, layout and rows in the order solve_mip has
/// always added them (the row order is part of the behaviour: Cbc's search depends on it).
/// Internal (see model.hpp).

#include <OsiClpSolverInterface.hpp>

#include <map>

#include "model.hpp"
#include "sites.hpp"

namespace dodeca::optimize::mip {

/// Clp scaling mode with the structural rows: 1 = equilibrium (the default, 3 = automatic,
/// picked geometric scaling and took 2–3× longer on the ring-of-six test, measured).
inline constexpr int kStructuralScaling = 1;

/// A built model.
struct Model {
  ModelData d;
  Layout L;
  LinearModel lp{0};
  std::map<int, int> layer_cols;  ///< layer → column of its binary ℓ_j (max_layers > 0)
  int integer_end = 0;            ///< columns L.total .. integer_end − 1 are the layer binaries
  bool symmetry_rows = false;     ///< the symmetry-breaking rows were added
};

/// Columns with their bounds and cost (maximise r), then the row groups: placement (eqs. 32–33),
/// flow (35–37), wake (38), layers, structure (40–44, when max_hover_deflection > 0), hover,
/// allocation (Fact V.2), the cones' initial outer approximation and symmetry breaking.
/// `rotors` must not be empty.
[[nodiscard]] Model build_model(const MipOptions& o, const ModuleParams& params, const SiteSet& sites,
                                std::vector<int> rotors);

/// Loads the model into `solver`, marks the integer columns, silences it and sets Clp's scaling.
void load_model(const Model& m, OsiClpSolverInterface& solver);

}  // namespace dodeca::optimize::mip
