// The score of a candidate: its checks in order, the objective values (Program III.3 by the
// Lawson iteration) and the surrogate of the pre-screening.
#include "dodeca/optimize/scoring.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include "candidate_model.hpp"
#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/structure/indicators.hpp"

namespace dodeca::optimize {

namespace {
constexpr std::array<const char*, 6> kObjectiveNames{"torque", "thrust", "ellipse", "sigma1", "sigma2", "power"};

Score infeasible(std::string why, int dof = 0) {
  Score s;
  s.feasible = false;
  s.reason = std::move(why);
  s.dof = dof;
  return s;
}

bool subspace_in_range(const allocation::PreparedProblem& p, const Matrix6& S) {
  return ((Matrix6::Identity() - p.H) * S).norm() <= allocation::kSubspaceInRange * S.norm();
}

/// Shared part of score / surrogate_score up to the prepared problem. Returns false with `out` set
/// when the candidate fails a constraint.
bool common_checks(const std::vector<ModuleSpec>& modules, const ModuleParams& params, const Constraints& constraints,
                   const KnownChecks& known, allocation::PreparedProblem& prepared, Score& out) {
  if (!known.shape) {
    if (std::string why = shape_error(modules, constraints); !why.empty()) {
      out = infeasible(why);
      return false;
    }
  }
  if (constraints.wake) {
    const double R = constraints.wake_disc_radius_m;
    std::optional<std::array<int, 2>> v;
    if (!known.shape) {
      v = first_wake_violation(modules, params, R);
    } else {
      for (int y : known.wake_sources)
        if (y >= 0 && !v) v = first_wake_violation_from(modules, params, R, y);
    }
    if (v) {
      out = infeasible("module " + std::to_string((*v)[0]) + " is in the wake of module " + std::to_string((*v)[1]));
      return false;
    }
  }
  allocation::AllocationProblem ap = detail::candidate_problem(modules, params);
  if (constraints.hover == HoverMode::kUniform) {
    detail::UniformHover h = detail::uniform_hover(ap);
    if (h.u.size() == 0) {
      out = infeasible("cannot hover: no upward thrust");
      return false;
    }
    if (!h.exact(ap.t_h)) {
      out = infeasible("no uniform hover input: residual of M_tt(u*1) = t^h is " + std::to_string(h.residual) + " N");
      return false;
    }
    ap.u_h = std::move(h.u);
  }
  // Either failure (a uniform u^h outside the input box is an InputError of prepare) means the
  // candidate cannot hover. Any basis of range(M_tt) gives the same score: the cheapest.
  if (const auto e = allocation::try_prepare(ap, prepared, allocation::RangeBasis::kAnyWhenFullRank)) {
    out = infeasible("cannot hover: " + e->message);
    return false;
  }
  if (prepared.rank != constraints.dof) {
    out = infeasible("DOF " + std::to_string(prepared.rank) + " != " + std::to_string(constraints.dof), prepared.rank);
    return false;
  }
  if (!constraints.min_authority.empty()) {
    const AllocationMatrix C = dynamics::pseudo_inverse(prepared.M_tt);
    for (const auto& ma : constraints.min_authority) {
      const double r = allocation::ball_radius(prepared, C, allocation::subspace_projector(ma.axis));
      if (r < ma.value) {
        std::ostringstream s;
        s << "authority " << allocation::subspace_names()[static_cast<std::size_t>(ma.axis)] << " = " << r << " < "
          << ma.value;
        out = infeasible(s.str(), prepared.rank);
        return false;
      }
    }
  }
  return true;
}

Score finish(Objective o, double value, double upper, int dof, bool exact) {
  Score s;
  s.feasible = true;
  s.value = value;
  s.merit = is_maximised(o) ? value : -value;
  s.upper = upper;
  s.dof = dof;
  s.exact = exact;
  return s;
}

/// The structural constraint (eqs. 40–44) on a scored candidate: only when it is otherwise
/// feasible and not cut off (the frame factorisation costs more than most Lawson solves).
Score check_deflection(Score s, const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                       const Constraints& constraints, const allocation::PreparedProblem& p) {
  if (!(constraints.max_hover_deflection_m > 0.0) || !s.feasible || s.cut_off) return s;
  const double d = hover_deflection(Configuration::create("candidate", modules, params), p.u_h);
  if (std::isfinite(d) && d <= constraints.max_hover_deflection_m) return s;
  std::ostringstream m;
  m << "hover deflection " << d << " m > max_hover_deflection " << constraints.max_hover_deflection_m << " m";
  return infeasible(m.str(), p.rank);
}

Score evaluate_objective(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                         const ScoreOptions& options, bool surrogate, LawsonHint* hint,
                         const allocation::PreparedProblem& p);

Score evaluate(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
               const Constraints& constraints, const ScoreOptions& options, bool surrogate, LawsonHint* hint,
               const KnownChecks& known = {}) {
  if (std::string why = constraints.validate(); !why.empty()) throw InputError(why);
  if (std::string why = options.validate(); !why.empty()) throw InputError(why);
  allocation::PreparedProblem p;
  Score out;
  if (!common_checks(modules, params, constraints, known, p, out)) return out;
  return check_deflection(evaluate_objective(modules, params, objective, options, surrogate, hint, p), modules, params,
                          constraints, p);
}

Score evaluate_objective(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                         const ScoreOptions& options, bool surrogate, LawsonHint* hint,
                         const allocation::PreparedProblem& p) {
  switch (objective) {
    case Objective::kTorque:
    case Objective::kThrust:
    case Objective::kEllipse: {
      const Matrix6 Q = objective_Q(objective, options);
      if (objective != Objective::kEllipse && !subspace_in_range(p, Q))
        return infeasible(std::string(to_string(objective)) + " subspace not in range(M_tt)", p.rank);
      if (surrogate) {
        const double r = allocation::ellipse_radius(p, dynamics::pseudo_inverse(p.M_tt), Q);
        return finish(objective, r, 0.0, p.rank, false);
      }
      const MinimaxResult m = minimax_ellipse(p, Q, options, hint);
      if (hint) hint->weights = m.weights;
      Score s = finish(objective, m.radius, m.upper, p.rank, m.converged);
      s.cut_off = m.cut_off;
      return s;
    }
    case Objective::kPower: {
      const double P = detail::hover_power(p.u_h);
      return finish(objective, P, P, p.rank, true);
    }
    case Objective::kSigma1:
    case Objective::kSigma2: {
      const Configuration c = Configuration::create("candidate", modules, params);
      structure::StructureOptions so;
      so.companions = false;
      const structure::StructureResult r = structure::analyze_structure(c, so);
      if (r.status != SolveStatus::kOptimal) return infeasible("structure: " + r.message, p.rank);
      const double v = objective == Objective::kSigma1 ? r.sigma1 : r.sigma2;
      return finish(objective, v, v, p.rank, true);
    }
  }
  return infeasible("unknown objective");
}

}  // namespace

const char* to_string(Objective o) noexcept { return kObjectiveNames[static_cast<std::size_t>(o)]; }

Objective objective_from_string(const std::string& name) {
  for (std::size_t i = 0; i < kObjectiveNames.size(); ++i)
    if (name == kObjectiveNames[i]) return static_cast<Objective>(i);
  throw InputError("--objective: unknown objective '" + name +
                   "' (expected torque, thrust, ellipse, sigma1, sigma2 or power)");
}

bool is_maximised(Objective o) noexcept {
  return o == Objective::kTorque || o == Objective::kThrust || o == Objective::kEllipse;
}

std::string ScoreOptions::validate() const {
  if (!(ellipse_s > 0.0) || !std::isfinite(ellipse_s)) return "--s: must be finite and > 0";
  if (!(minimax_tolerance > 0.0)) return "minimax_tolerance: must be > 0";
  if (minimax_max_iterations < 1) return "minimax_max_iterations: must be >= 1";
  return {};
}

Matrix6 objective_Q(Objective o, const ScoreOptions& options) {
  switch (o) {
    case Objective::kTorque: return allocation::subspace_projector(allocation::Subspace::kTorque3d);
    case Objective::kThrust: return allocation::subspace_projector(allocation::Subspace::kThrust3d);
    case Objective::kEllipse: return allocation::ellipse_Qs(options.ellipse_s);
    default: throw InputError(std::string("objective ") + to_string(o) + " has no ellipse matrix Q");
  }
}

MinimaxResult minimax_ellipse(const allocation::PreparedProblem& p, const Matrix6& Q, const ScoreOptions& options,
                              const LawsonHint* hint) {
  allocation::LawsonOptions lo;
  lo.tolerance = options.minimax_tolerance;
  lo.max_iterations = options.minimax_max_iterations;
  return allocation::minimax_ellipse(p, Q, lo, hint);
}

Score score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
            const Constraints& constraints, const ScoreOptions& options) {
  return evaluate(modules, params, objective, constraints, options, false, nullptr);
}

Score score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
            const Constraints& constraints, const ScoreOptions& options, LawsonHint* hint) {
  return evaluate(modules, params, objective, constraints, options, false, hint);
}

Score score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
            const Constraints& constraints, const ScoreOptions& options, LawsonHint* hint, const KnownChecks& known) {
  return evaluate(modules, params, objective, constraints, options, false, hint, known);
}

Score surrogate_score(const std::vector<ModuleSpec>& modules, const ModuleParams& params, Objective objective,
                      const Constraints& constraints, const ScoreOptions& options) {
  return evaluate(modules, params, objective, constraints, options, true, nullptr);
}

}  // namespace dodeca::optimize
