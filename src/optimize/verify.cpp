// The independent re-check of a returned configuration, outside any model (`verify`).
#include <exception>
#include <optional>

#include "candidate_model.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/structure/indicators.hpp"

namespace dodeca::optimize {

Verification verify(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                    const Constraints& constraints, const ScoreOptions& options) {
  Verification v;
  std::optional<Configuration> c;
  try {
    c = Configuration::create("verify", modules, params);
  } catch (const InputError& e) {
    v.message = e.what();
    return v;
  }
  v.valid = true;
  const ActuationMatrix M = actuation_matrix(*c);
  v.dof = degrees_of_freedom(M);
  v.wake_violations = static_cast<int>(wake_violations(modules, params, constraints.wake_disc_radius_m).size());
  try {
    switch (objective) {
      case Objective::kTorque:
      case Objective::kThrust:
      case Objective::kEllipse: {
        std::optional<VectorX> uh;
        if (constraints.hover == HoverMode::kUniform) {
          uh = VectorX::Constant(c->size(), hover_wrench(*c)(kFz) / M.row(kFz).sum());
        }
        const auto p = allocation::prepare(allocation::make_problem(*c, uh));
        const allocation::ProgramResult r = allocation::largest_ellipse(p, objective_Q(objective, options));
        v.program_status = r.status;
        v.value = r.radius;
        if (r.status != SolveStatus::kOptimal) v.message = "Program III.3: " + r.solver_status;
        break;
      }
      case Objective::kPower: {
        v.value = detail::hover_power(summarize(*c).hover_input_pinv);
        v.program_status = SolveStatus::kOptimal;
        break;
      }
      case Objective::kSigma1:
      case Objective::kSigma2: {
        const structure::StructureResult r = structure::analyze_structure(*c);
        v.program_status = r.status;
        v.value = objective == Objective::kSigma1 ? r.sigma1 : r.sigma2;
        if (r.status != SolveStatus::kOptimal) v.message = "structure: " + r.message;
        break;
      }
    }
  } catch (const std::exception& e) {
    v.message = e.what();
    v.program_status = SolveStatus::kInfeasible;
  }
  return v;
}

}  // namespace dodeca::optimize
