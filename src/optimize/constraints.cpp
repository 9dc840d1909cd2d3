// The constraints of a configuration search (Sections V.B–V.E): their validation, the shape of a
// candidate, the violation measure the search walks down, and the proven infeasibility reasons.
#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <sstream>

#include "candidate_model.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::optimize {

namespace {
/// Weight of the relative uniform-hover residual in the violation measure (HoverMode::kUniform):
/// a residual of 10 % of the weight counts as one wake pair.
constexpr double kUniformHoverWeight = 10.0;
/// Violation of a candidate that is not a connected set of distinct lattice points.
constexpr double kInvalidViolation = 1e6;
/// Violation of a frame that is a mechanism (no finite deflection), as a missing hover.
constexpr double kMechanismViolation = 3.0;
}  // namespace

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
  const allocation::AllocationProblem ap = detail::candidate_problem(modules, params);
  const int rank = degrees_of_freedom(ap.M_tt);
  v += 2.0 * std::abs(rank - c.dof);
  if (c.hover == HoverMode::kUniform) {
    // Distance from a uniform hover input: the wrench residual relative to the weight (no upward
    // thrust at all counts as the whole weight).
    const detail::UniformHover h = detail::uniform_hover(ap);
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

}  // namespace dodeca::optimize
