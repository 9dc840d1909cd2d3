#pragma once
/// @file The warm start of the mixed-integer model: a given configuration placed in the site set
/// (a module at the root, rotated so the symmetry rows hold), its binaries fixed and the LP for
/// the continuous variables cut into the cones. Internal (see model.hpp).

#include <OsiClpSolverInterface.hpp>
#include <OsiRowCut.hpp>

#include <memory>
#include <string>
#include <vector>

#include "build.hpp"

namespace dodeca::optimize::mip {

/// Where a start configuration sits in the model.
struct StartPlacement {
  std::vector<int> option;  ///< option index per site, −1 for an empty site
  int root_module = 0;      ///< the module placed at the root
  int rotation = 0;         ///< number of 120° rotations about z applied
};

/// Places `start` in the site set: every module as the root in turn, each of the 3 rotations
/// about z (only the identity without symmetry rows); returns "" and fills `placement`, or why
/// no placement fits.
[[nodiscard]] std::string place_start(const std::vector<ModuleSpec>& start, const std::vector<LatticePoint>& sites,
                                      const std::vector<Option>& opts, bool symmetry_rows, StartPlacement& placement);

/// A warm start ready for Cbc.
struct WarmStart {
  bool used = false;           ///< placed, inside the cones and the structural bound
  std::string message;         ///< how it was placed, or why it was skipped
  std::vector<double> x;       ///< the model point (when used)
  std::vector<OsiRowCut> cuts;  ///< the tangent cuts that brought it into the cones (globally valid)
  std::unique_ptr<CoinWarmStart> basis;  ///< its LP basis, primal feasible for the relaxation
};

/// Places `start` (see place_start) and solves the LP with its binaries fixed, adding tangent
/// cuts until the point lies in the cones; the structural constraint is decided exactly by its
/// hover deflection. `solver` holds the loaded model; `seconds` bounds the LP (wall clock);
/// `site_note` (how the sites were extended for the start) prefixes the placement messages.
[[nodiscard]] WarmStart warm_start(const Model& m, const OsiClpSolverInterface& solver,
                                   const std::vector<ModuleSpec>& start, const MipOptions& o,
                                   const ModuleParams& params, double seconds, const std::string& site_note);

/// Adds the start's cuts to `solver` and gives it the start's basis.
void apply_warm_start(const WarmStart& ws, OsiClpSolverInterface& solver);

}  // namespace dodeca::optimize::mip
