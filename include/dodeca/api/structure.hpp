#pragma once
/// @file Capability "structure": the space-frame analysis of Section IV — σ1 (eq. 28), σ2 (eq. 31),
/// the companion indicators, ratios to the quadrotor (Table I), one load case turned into joint
/// and member fields, the modal analysis, and the frame's pictures and exports.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <cstdint>
#include <functional>
#include <string>

#include "dodeca/api/schema.hpp"
#include "dodeca/cancel.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/structure/frame_export.hpp"
#include "dodeca/structure/indicators.hpp"
#include "dodeca/structure/modal.hpp"

namespace dodeca::api {

struct StructureRequest {
  /// worst (σ2's worst-case unit forces, fig. 13) | sigma1 (σ1's, fig. 12) | hover | full-thrust
  std::string load_case = "worst";
  std::string backend = "cholmod";      ///< sparse factorisation: cholmod | ldlt
  bool balanced_only = false;           ///< Deviation from eqs. (28)/(31): balanced force vectors only
  bool relative = true;                 ///< also the ratios to the quadrotor (one analysis more)
  bool modal = false;                   ///< also the lowest natural frequencies
  /// Progress of the σ2 member solves (members done, total), or empty (StructureOptions::progress).
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  /// Requested (Ctrl-C): the σ2 member solves stop; the report then has result.status
  /// kInterrupted, σ2 over the members solved (not certified) and no load case, reference or modes.
  CancelToken cancel;
};

/// The computation options of StructureRequest: load_case, backend, balanced_only, relative, modal.
[[nodiscard]] const Schema<StructureRequest>& structure_schema();

/// The frame fields of a load case: displacements, rotations, member axial loads and applied forces.
struct LoadCaseFields {
  std::string name;
  structure::FrameFields fields;
  VectorX load;         ///< the joint load vector P (6 n^jt)
  nlohmann::json json;  ///< the `load_case` object of `dodeca structure --json`
};

struct StructureReport {
  std::string name;
  int modules = 0;
  TubeParams tube;
  StructureRequest request;
  structure::SparseBackend backend = structure::SparseBackend::kCholmod;  ///< request.backend parsed
  std::shared_ptr<const structure::FrameAnalysis> analysis;  ///< frame, section and factorisation
  structure::StructureResult result;
  double sigma1_rel_quadrotor = 0.0;  ///< NaN unless request.relative
  double sigma2_rel_quadrotor = 0.0;
  LoadCaseFields load_case;
  std::optional<structure::ModalResult> modal;
};

/// Analyses `c`. @throws InputError for bad options (naming the option) or a degenerate tube
/// section; InfeasibleError if the frame is a mechanism; SolverError if a solver fails.
[[nodiscard]] StructureReport structure(const Configuration& c, const StructureRequest& request = {});

/// The fields of the unit force vector `forces` (3 n^jt) applied to the frame: what figs. 12–13
/// draw for σ1's and σ2's worst cases.
[[nodiscard]] structure::FrameFields fields_for_forces(const structure::FrameAnalysis& fa, const VectorX& forces);

/// The `dodeca structure --json` object: name, modules, joints, members, sigma1, sigma2,
/// sigma1_rel_quadrotor, sigma2_rel_quadrotor, worst_member, companions, sigma2_method,
/// sigma2_certified, balanced_forces_only, units, section, load_case, solver, modal.
[[nodiscard]] nlohmann::json to_json(const StructureReport& r);

/// Writes what the user asked for: a picture of the deformed frame (.png/.svg), a VTK .vtu with
/// the fields, a Frame3DD .3dd input with the load case (each skipped when its path is empty).
/// @throws InputError naming a file that cannot be written.
void write_structure_files(const StructureReport& r, const std::string& picture, const std::string& vtu,
                           const std::string& frame3dd);

}  // namespace dodeca::api
