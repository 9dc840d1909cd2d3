#pragma once
/// @file The Cbc run of the mixed-integer model (one branch and bound over the outer
/// approximation, Section V.F) and the status of its result. Internal (see model.hpp).

#include <OsiClpSolverInterface.hpp>

#include <string>
#include <vector>

#include "build.hpp"
#include "cone_cuts.hpp"

namespace dodeca::optimize::mip {

/// What the run established.
struct CbcOutcome {
  bool ran = false;         ///< Cbc's branch and bound was started (enough time left)
  bool proven = false;      ///< Cbc proved the outer approximation's optimum within the time
  bool infeasible = false;  ///< Cbc proved the model infeasible within the time
  bool interrupted = false;  ///< cancellation was requested (MipOptions::cancel)
  bool node_limited = false; ///< Cbc stopped at MipOptions::node_limit
  bool has_bound = false;   ///< a valid upper bound on r: Cbc's (root processed) or the root LP's
  double bound = kInf;
  std::vector<double> best_x;  ///< Cbc's final incumbent (empty if none)
};

/// The root LP (from the start's basis when `start_basis`), then Cbc with the cone cut generator,
/// solver type 4 and an event handler that rejects candidates outside a cone and keeps the best
/// exactly re-scored incumbent in `out` (found, best, score, model_value); `start_x` (optional)
/// is Cbc's first incumbent. Stops at `o.time_limit` seconds after `t0`. Fills out.nodes,
/// out.cuts_added, out.rejected.
[[nodiscard]] CbcOutcome run_cbc(const Model& m, OsiClpSolverInterface& solver, bool start_basis,
                                 const std::vector<double>& start_x, const MipOptions& o, const ModuleParams& params,
                                 const ProgressCallback& progress, Clock::time_point t0, MipResult& out);

/// Adopts Cbc's final incumbent `x` unless an earlier one scored better outside the model, and
/// records its cone violation.
void adopt_final_incumbent(const Model& m, const std::vector<double>& x, const MipOptions& o,
                           const ModuleParams& params, MipResult& out);

/// The structural constraint checked outside the model for the reported configuration: ‖K⁺c‖ by
/// the structure library (its own frame) against the model's (J_V, k_D), as norms. Fills
/// out.has_hover_deflection and the two deflections; returns "" or the note for the message.
[[nodiscard]] std::string check_hover_deflection(const Model& m, const MipOptions& o, const ModuleParams& params,
                                                 MipResult& out);

/// Status, message, bound and gap of the result from the run's outcome (`deflection_note`
/// non-empty: the structural check failed, appended to the message).
void classify(const CbcOutcome& run, const std::string& deflection_note, double minimax_tolerance, MipResult& out);

}  // namespace dodeca::optimize::mip
