// solve_mip: the mixed-integer model of Section V composed from its parts (src/optimize/mip/).
#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dodeca/optimize/mip.hpp"
#include "build.hpp"
#include "cbc_run.hpp"
#include "sites.hpp"
#include "warm_start.hpp"

namespace dodeca::optimize {

std::string MipOptions::validate() const {
  if (objective != Objective::kTorque)
    return std::string("--method mip: objective '") + to_string(objective) +
           "' is not in the mixed-integer model (only torque, Program V.1); use --method search";
  if (constraints.dof != 6 && constraints.dof != 4) return "--method mip: --dof must be 6 or 4 (H fixed), got " + std::to_string(constraints.dof);
  if (modules < 1) return "--modules: must be >= 1";
  if (!(time_limit > 0.0)) return "--time-limit: must be > 0";
  if (node_limit < 0) return "--node-limit: expected >= 0 (0: none), got " + std::to_string(node_limit);
  if (symmetric_samples < 0) return "--start-samples: expected >= 0 (0: none), got " + std::to_string(symmetric_samples);
  if (threads < 1) return "--threads: must be >= 1";
  if (!(force_big_m > 0.0)) return "force_big_m: must be > 0";
  if (!(cone_violation > 0.0)) return "cone_violation: must be > 0";
  if (!(fractional_cone_violation >= cone_violation)) return "fractional_cone_violation: must be >= cone_violation";
  if (root_cut_passes < 0) return "root_cut_passes: must be >= 0 (0 = no root loop)";
  if (initial_cone_directions < 6 || initial_cone_directions > 26) return "initial_cone_directions: must be in 6..26";
  if (initial_option_directions < 6 || initial_option_directions > 26) return "initial_option_directions: must be in 6..26";
  if (sites) {
    if (std::find(sites->begin(), sites->end(), LatticePoint{0, 0, 0}) == sites->end())
      return "sites: must contain the root (0, 0, 0)";
    if (fixed_positions && static_cast<int>(sites->size()) != modules)
      return "sites: with fixed_positions the number of sites must equal --modules";
  }
  if (!constraints.min_authority.empty()) return "--method mip: --min-authority is not in the model; use --method search";
  if (!(std::isfinite(max_hover_deflection) && max_hover_deflection >= 0.0)) {
    std::ostringstream os;
    os << "max_hover_deflection: must be finite and >= 0 (metres, 0 = off), got " << max_hover_deflection;
    return os.str();
  }
  if (!(deflection_violation > 0.0)) return "deflection_violation: must be > 0";
  if (!(fractional_deflection_violation >= deflection_violation))
    return "fractional_deflection_violation: must be >= deflection_violation";
  if (std::string w = constraints.validate(); !w.empty()) return w;
  return score.validate();
}

MipResult solve_mip(const MipOptions& o_in, const ModuleParams& params, const ProgressCallback& progress) {
  if (std::string why = o_in.validate(); !why.empty()) throw InputError(why);
  MipOptions o = o_in;
  o.constraints.hover = HoverMode::kUniform;
  const auto t0 = mip::Clock::now();
  auto elapsed_s = [&] { return std::chrono::duration<double>(mip::Clock::now() - t0).count(); };
  MipResult out;
  if (o.modules < o.constraints.dof) {
    out.status = SolveStatus::kInfeasible;
    out.message = std::to_string(o.constraints.dof) + "DOF needs at least " + std::to_string(o.constraints.dof) +
                  " modules (rank M_tt <= n), got " + std::to_string(o.modules);
    return out;
  }
  const mip::SiteSet sites = mip::candidate_sites(o);
  std::vector<int> rotors = mip::candidate_rotors(o.constraints);
  if (rotors.empty()) {
    out.status = SolveStatus::kInfeasible;
    out.message = "no allowed rotor direction is compatible with the fixed H of " + std::to_string(o.constraints.dof) + "DOF";
    return out;
  }
  const mip::Model model = mip::build_model(o, params, sites, std::move(rotors));
  OsiClpSolverInterface solver;
  mip::load_model(model, solver);
  mip::WarmStart start;
  if (o.start) {
    start = mip::warm_start(model, solver, *o.start, o, params, o.time_limit - elapsed_s(), sites.note);
    if (start.used) mip::apply_warm_start(start, solver);
    out.start_used = start.used;
    out.start_model_value = start.used ? start.x[static_cast<std::size_t>(model.L.r)] : 0.0;
    out.start_message = start.message;
  }
  out.sites = model.L.N;
  out.rows = solver.getNumRows();
  out.columns = solver.getNumCols();
  mip::CbcOutcome run = mip::run_cbc(model, solver, start.used, start.x, o, params, progress, t0, out);
  out.seconds = elapsed_s();
  mip::adopt_final_incumbent(model, run.best_x, o, params, out);
  const std::string deflection_note = mip::check_hover_deflection(model, o, params, out);
  run.interrupted = o.cancel.requested();
  mip::classify(run, deflection_note, o.score.minimax_tolerance, out);
  return out;
}

}  // namespace dodeca::optimize
