#include "dodeca/optimize/scoring.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>

#include "dodeca/allocation/programs.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/structure/indicators.hpp"
#include "dodeca/structure/load_cases.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::optimize {

namespace {
constexpr std::array<const char*, 6> kObjectiveNames{"torque", "thrust", "ellipse", "sigma1", "sigma2", "power"};
/// Exponent of the hover power model P ∝ u^{3/2} (Section III.B.3).
constexpr double kPowerExponent = 1.5;
/// Weight of the relative uniform-hover residual in the violation measure (HoverMode::kUniform):
/// a residual of 10 % of the weight counts as one wake pair.
constexpr double kUniformHoverWeight = 10.0;
/// Violation of a candidate that is not a connected set of distinct lattice points.
constexpr double kInvalidViolation = 1e6;
/// Violation of a frame that is a mechanism (no finite deflection), as a missing hover.
constexpr double kMechanismViolation = 3.0;

Score infeasible(std::string why, int dof = 0) {
  Score s;
  s.feasible = false;
  s.reason = std::move(why);
  s.dof = dof;
  return s;
}

}  // namespace

std::string shape_error(const std::vector<ModuleSpec>& m, const Constraints& c) {
  if (m.empty()) return "no modules";
  // Duplicates by pairwise comparison up to kPairwiseDuplicates modules (no allocation: the
  // search checks every candidate), by an ordered set above; either way the first module whose
  // point an earlier one has is named.
  constexpr std::size_t kPairwiseDuplicates = 64;
  std::set<LatticePoint> seen;
  const auto& allowed = c.allowed_rotors.empty() ? upward_rotors() : c.allowed_rotors;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!geometry::is_lattice_point(m[i].lattice)) return "module " + std::to_string(i) + ": odd lattice parity";
    bool duplicate = false;
    if (m.size() <= kPairwiseDuplicates) {
      for (std::size_t j = 0; j < i && !duplicate; ++j) duplicate = m[j].lattice == m[i].lattice;
    } else {
      duplicate = !seen.insert(m[i].lattice).second;
    }
    if (duplicate) return "module " + std::to_string(i) + ": duplicate position";
    if (std::find(allowed.begin(), allowed.end(), m[i].rotor) == allowed.end())
      return "module " + std::to_string(i) + ": rotor " + std::to_string(m[i].rotor) + " not allowed";
  }
  if (!is_connected(m)) return "disconnected";
  if (c.max_layers > 0) {
    std::set<int> layers;
    for (const auto& s : m) layers.insert(geometry::layer_of(s.lattice));
    if (static_cast<int>(layers.size()) > c.max_layers)
      return std::to_string(layers.size()) + " layers > --layers " + std::to_string(c.max_layers);
  }
  return {};
}

namespace {

bool subspace_in_range(const allocation::PreparedProblem& p, const Matrix6& S) {
  return ((Matrix6::Identity() - p.H) * S).norm() <= allocation::kSubspaceInRange * S.norm();
}

/// The allocation problem of a candidate: M_tt of Fact II.6 (centred), the hover wrench t^h of
/// its weight, the input box; u^h left to `prepare` (minimum norm) unless set by the caller.
allocation::AllocationProblem candidate_problem(const std::vector<ModuleSpec>& modules, const ModuleParams& params) {
  allocation::AllocationProblem ap;
  ap.M_tt = candidate_actuation(modules, params);
  ap.t_h = Wrench::Zero();
  ap.t_h(kFz) = static_cast<double>(modules.size()) * params.mass_kg * kGravity;
  ap.u_min = params.u_min;
  ap.u_max = params.u_max;
  return ap;
}

/// The uniform hover input u^h = ū·1 with ū from the vertical balance, and the wrench residual
/// ‖M_tt(ū·1) − t^h‖ (N) it leaves; without upward thrust `u` is empty and the residual is the weight.
struct UniformHover {
  VectorX u;
  double residual = 0.0;
  [[nodiscard]] bool exact(const Wrench& t_h) const {
    return u.size() > 0 && residual <= tol::kLpFeasibility * std::max(t_h.norm(), 1.0);
  }
};

UniformHover uniform_hover(const allocation::AllocationProblem& ap) {
  UniformHover h;
  const double vertical = ap.M_tt.row(kFz).sum();
  if (!(vertical > 0.0)) {
    h.residual = ap.t_h.norm();
    return h;
  }
  h.u = VectorX::Constant(ap.M_tt.cols(), ap.t_h(kFz) / vertical);
  h.residual = (ap.M_tt * h.u - ap.t_h).norm();
  return h;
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
  allocation::AllocationProblem ap = candidate_problem(modules, params);
  if (constraints.hover == HoverMode::kUniform) {
    UniformHover h = uniform_hover(ap);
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
  try {
    prepared = allocation::prepare(ap);
  } catch (const InfeasibleError& e) {
    out = infeasible(std::string("cannot hover: ") + e.what());
    return false;
  } catch (const InputError& e) {  // a uniform u^h outside the input box
    out = infeasible(std::string("cannot hover: ") + e.what());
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
      double P = 0.0;
      for (Eigen::Index j = 0; j < p.u_h.size(); ++j) P += std::pow(std::max(p.u_h(j), 0.0), kPowerExponent);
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

namespace {

/// Connectivity of the points point(0..n−1) but `skip`: a bitmask search for n ≤ 64 (no
/// allocation), `connected_components` above.
template <class PointOf>
bool connected_points(int n, const PointOf& point, int skip) {
  constexpr int kMaskBits = 64;
  if (n > kMaskBits) {
    std::vector<LatticePoint> rest;
    for (int i = 0; i < n; ++i)
      if (i != skip) rest.push_back(point(i));
    return rest.empty() || connected_components(rest).size() == 1;
  }
  std::uint64_t todo = n == kMaskBits ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  if (skip >= 0 && skip < n) todo &= ~(std::uint64_t{1} << skip);
  if (todo == 0) return true;
  std::uint64_t frontier = todo & (~todo + 1);  // lowest remaining point
  todo &= ~frontier;
  while (frontier != 0) {
    const int i = __builtin_ctzll(frontier);
    frontier &= frontier - 1;
    for (std::uint64_t rest = todo; rest != 0; rest &= rest - 1) {
      const int j = __builtin_ctzll(rest);
      if (geometry::are_neighbours(point(i), point(j))) {
        todo &= ~(std::uint64_t{1} << j);
        frontier |= std::uint64_t{1} << j;
      }
    }
  }
  return todo == 0;
}

}  // namespace

bool is_connected(const std::vector<LatticePoint>& points, int skip) {
  return connected_points(static_cast<int>(points.size()),
                          [&](int i) -> const LatticePoint& { return points[static_cast<std::size_t>(i)]; }, skip);
}

bool is_connected(const std::vector<ModuleSpec>& modules, int skip) {
  return connected_points(static_cast<int>(modules.size()),
                          [&](int i) -> const LatticePoint& { return modules[static_cast<std::size_t>(i)].lattice; },
                          skip);
}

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

const std::vector<int>& upward_rotors() {
  static const std::vector<int> up = [] {
    std::vector<int> v;
    for (const auto& d : geometry::rotor_directions())
      if (d.eta.z() > tol::kGeometry) v.push_back(d.index);
    return v;
  }();
  return up;
}

std::string Constraints::validate() const {
  if (dof < 4 || dof > 6) return "--dof: expected 4, 5 or 6, got " + std::to_string(dof);
  if (max_layers < 0) return "--layers: must be >= 1, got " + std::to_string(max_layers);
  if (!(std::isfinite(max_hover_deflection_m) && max_hover_deflection_m >= 0.0)) {
    std::ostringstream m;
    m << "--max-hover-deflection: must be finite and >= 0 (metres, 0 = off), got " << max_hover_deflection_m;
    return m.str();
  }
  if (!(wake_disc_radius_m > 0.0) || !std::isfinite(wake_disc_radius_m))
    return "wake_disc_radius_m: must be finite and > 0";
  for (const auto& a : min_authority)
    if (!std::isfinite(a.value) || a.value < 0.0)
      return std::string("--min-authority ") + allocation::subspace_names()[static_cast<std::size_t>(a.axis)] +
             ": must be finite and >= 0";
  for (int r : allowed_rotors)
    if (r < 0 || r >= geometry::kNumDirections) return "allowed_rotors: index " + std::to_string(r) + " not in H";
  return {};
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

bool in_wake(const Vector3& p_x_m, const Vector3& p_y_m, const Vector3& eta_y, double R) {
  const Vector3 d = p_x_m - p_y_m;
  const double a = -d.dot(eta_y);  // distance downstream along −η
  // Distance from p_x to the half-infinite cylinder of radius R: lateral excess over R beside
  // it (a ≥ 0), or the distance to its rim disc upstream (a < 0); in the wake when < R.
  if (a < -R) return false;
  const double rho2 = std::max(d.squaredNorm() - a * a, 0.0);  // squared distance from the axis
  if (rho2 >= 4.0 * R * R) return false;                         // lateral excess ≥ R
  if (a >= 0.0) return true;
  const double lateral = std::max(0.0, std::sqrt(rho2) - R);
  return a * a + lateral * lateral < R * R;
}

std::vector<std::array<int, 2>> wake_violations(const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                                                double R) {
  std::vector<std::array<int, 2>> out;
  const auto& H = geometry::rotor_directions();
  const int n = static_cast<int>(modules.size());
  std::vector<Vector3> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = geometry::lattice_to_body(modules[static_cast<std::size_t>(i)].lattice) * params.inradius_m;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      if (x != y && in_wake(p[static_cast<std::size_t>(x)], p[static_cast<std::size_t>(y)],
                            H[static_cast<std::size_t>(modules[static_cast<std::size_t>(y)].rotor)].eta, R))
        out.push_back({x, y});
  return out;
}

std::optional<std::array<int, 2>> first_wake_violation(const std::vector<ModuleSpec>& modules,
                                                       const ModuleParams& params, double R, int except_source) {
  const auto& H = geometry::rotor_directions();
  const int n = static_cast<int>(modules.size());
  for (int x = 0; x < n; ++x) {
    const Vector3 p_x = geometry::lattice_to_body(modules[static_cast<std::size_t>(x)].lattice) * params.inradius_m;
    for (int y = 0; y < n; ++y) {
      if (x == y || y == except_source) continue;
      const auto& m = modules[static_cast<std::size_t>(y)];
      if (in_wake(p_x, geometry::lattice_to_body(m.lattice) * params.inradius_m,
                  H[static_cast<std::size_t>(m.rotor)].eta, R))
        return std::array<int, 2>{x, y};
    }
  }
  return std::nullopt;
}

std::optional<std::array<int, 2>> first_wake_violation_from(const std::vector<ModuleSpec>& modules,
                                                            const ModuleParams& params, double R, int source) {
  const auto& m = modules[static_cast<std::size_t>(source)];
  const Vector3 p_y = geometry::lattice_to_body(m.lattice) * params.inradius_m;
  const Vector3& eta = geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)].eta;
  for (int x = 0; x < static_cast<int>(modules.size()); ++x)
    if (x != source &&
        in_wake(geometry::lattice_to_body(modules[static_cast<std::size_t>(x)].lattice) * params.inradius_m, p_y, eta, R))
      return std::array<int, 2>{x, source};
  return std::nullopt;
}

ActuationMatrix candidate_actuation(const std::vector<ModuleSpec>& modules, const ModuleParams& params) {
  const int n = static_cast<int>(modules.size());
  Vector3 c = Vector3::Zero();
  std::vector<Vector3> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    p[static_cast<std::size_t>(i)] = geometry::lattice_to_body(modules[static_cast<std::size_t>(i)].lattice);
    c += p[static_cast<std::size_t>(i)];
  }
  c /= std::max(n, 1);
  ActuationMatrix M(6, n);
  for (int i = 0; i < n; ++i) {
    const auto& m = modules[static_cast<std::size_t>(i)];
    M.col(i) = actuation_column(m.rotor, m.spin, (p[static_cast<std::size_t>(i)] - c) * params.inradius_m, params);
  }
  return M;
}

Wrench actuation_column(int rotor, Spin spin, const Vector3& centred_position_m, const ModuleParams& params) {
  const Vector3& eta = geometry::rotor_directions()[static_cast<std::size_t>(rotor)].eta;
  Wrench col;
  col.head<3>() = params.thrust_coefficient_n * eta;
  col.tail<3>() = params.torque_coefficient_nm * spin_sign(spin) * eta +
                  params.thrust_coefficient_n * centred_position_m.cross(eta);
  return col;
}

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
        const VehicleSummary s = summarize(*c);
        v.value = 0.0;
        for (Eigen::Index j = 0; j < s.hover_input_pinv.size(); ++j)
          v.value += std::pow(std::max(s.hover_input_pinv(j), 0.0), kPowerExponent);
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

double violation_measure(const std::vector<ModuleSpec>& modules, const ModuleParams& params, const Constraints& c) {
  Constraints free = c;
  free.max_layers = 0;
  if (!shape_error(modules, free).empty()) return kInvalidViolation;
  double v = 0.0;
  if (c.wake) v += static_cast<double>(wake_violations(modules, params, c.wake_disc_radius_m).size());
  if (c.max_layers > 0) {
    std::set<int> layers;
    for (const auto& m : modules) layers.insert(geometry::layer_of(m.lattice));
    v += std::max(0, static_cast<int>(layers.size()) - c.max_layers);
  }
  const allocation::AllocationProblem ap = candidate_problem(modules, params);
  const int rank = degrees_of_freedom(ap.M_tt);
  v += 2.0 * std::abs(rank - c.dof);
  if (c.hover == HoverMode::kUniform) {
    // Distance from a uniform hover input: the wrench residual relative to the weight (no upward
    // thrust at all counts as the whole weight).
    const UniformHover h = uniform_hover(ap);
    if (!h.exact(ap.t_h)) v += kUniformHoverWeight * h.residual / ap.t_h(kFz);
  }
  try {
    const auto p = allocation::prepare(ap);
    // Lexicographic: the frame factorisation is only paid once every other constraint holds, and
    // the deflection term 1 − λ/d stays below 1, under a wake pair, a DOF deficit or no hover, so
    // the repair walk never trades a too-soft frame for a broken vehicle.
    if (c.max_hover_deflection_m > 0.0 && v == 0.0) {
      const double d = hover_deflection(Configuration::create("candidate", modules, params), p.u_h);
      v += std::isfinite(d) ? std::max(0.0, 1.0 - c.max_hover_deflection_m / d) : kMechanismViolation;
    }
    if (!c.min_authority.empty()) {
      const AllocationMatrix C = dynamics::pseudo_inverse(p.M_tt);
      for (const auto& ma : c.min_authority) {
        const double r = allocation::ball_radius(p, C, allocation::subspace_projector(ma.axis));
        if (r < ma.value && ma.value > 0.0) v += (ma.value - r) / ma.value;
      }
    }
  } catch (const std::exception&) {
    v += 3.0;
  }
  return v;
}

double hover_deflection(const std::vector<ModuleSpec>& modules, const ModuleParams& params, HoverMode hover) {
  const Configuration config = Configuration::create("hover-deflection", modules, params);
  const allocation::AllocationProblem ap = candidate_problem(modules, params);
  if (hover == HoverMode::kMinNorm) return hover_deflection(config, dynamics::pseudo_inverse(ap.M_tt) * ap.t_h);
  const UniformHover h = uniform_hover(ap);
  return h.u.size() > 0 ? hover_deflection(config, h.u) : std::nan("");
}

std::string infeasibility_reason(int n, const Constraints& c, const ModuleParams& p) {
  if (n < c.dof)
    return std::to_string(c.dof) + "DOF needs at least " + std::to_string(c.dof) + " modules (rank M_tt <= n), got " +
           std::to_string(n);
  const double half = (p.u_max - p.u_min) / 2.0;
  const double arm = (n - 1) * geometry::kNeighbourDistance * p.inradius_m;
  for (const auto& m : c.min_authority) {
    const int a = static_cast<int>(m.axis);
    const bool force = m.axis == allocation::Subspace::kThrust3d || (a >= static_cast<int>(allocation::Subspace::kFx) &&
                                                                      a <= static_cast<int>(allocation::Subspace::kFz));
    const double col = force ? p.thrust_coefficient_n : p.torque_coefficient_nm + p.thrust_coefficient_n * arm;
    const double bound = n * col * half;
    if (m.value > bound) {
      std::ostringstream s;
      s << "minimum authority " << allocation::subspace_names()[static_cast<std::size_t>(a)] << " = " << m.value
        << " exceeds " << bound << ", the largest any " << n << "-module vehicle can reach";
      return s.str();
    }
  }
  return {};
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
