#pragma once
// Shared fixtures of the unit tests of the mixed-integer model's parts (mip_*_test.cpp): small
// site sets, a model of them, and the LP relaxation with some columns fixed.

#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <utility>
#include <vector>

#include "dodeca/config/builtins.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "optimize/mip/build.hpp"
#include "optimize/mip/model.hpp"

namespace dodeca::optimize::mip_test {

/// The quadrotor's rhombus (4 sites in one layer, the root among them).
inline std::vector<LatticePoint> rhombus() {
  const Configuration quad = builtin("quadrotor");
  std::vector<LatticePoint> pos;
  for (const auto& m : quad.modules()) pos.push_back(m.lattice);
  return pos;
}

/// The quadrotor's modules (vertical rotors, alternating spins: a uniform hover input).
inline std::vector<ModuleSpec> quadrotor_modules() {
  const Configuration quad = builtin("quadrotor");
  return quad.modules();
}

/// The root and its six in-layer neighbours (a hexagon).
inline std::vector<LatticePoint> hexagon() {
  std::vector<LatticePoint> sites{{0, 0, 0}};
  for (const auto& d : geometry::neighbour_offsets())
    if (geometry::layer_of(d) == 0) sites.push_back(d);
  return sites;
}

/// Options of a 4DOF model on `sites` with vertical rotors and n modules (free positions).
inline MipOptions four_dof(const std::vector<LatticePoint>& sites, int n) {
  MipOptions o;
  o.modules = n;
  o.sites = sites;
  o.constraints.dof = 4;
  o.constraints.hover = HoverMode::kUniform;
  o.constraints.allowed_rotors = {geometry::up_direction()};
  return o;
}

/// The model of `o` (sites and rotors as solve_mip chooses them).
inline mip::Model model_of(const MipOptions& o, const ModuleParams& params = {}) {
  return mip::build_model(o, params, mip::candidate_sites(o), mip::candidate_rotors(o.constraints));
}

/// Index of option (rotor, spin) in the model data.
inline int option_index(const mip::ModelData& d, int rotor, Spin spin) {
  for (std::size_t k = 0; k < d.opts.size(); ++k)
    if (d.opts[k].rotor == rotor && d.opts[k].spin == spin) return static_cast<int>(k);
  return -1;
}

/// Index of a lattice point in the model's sites (−1 if absent).
inline int site_index(const mip::ModelData& d, const LatticePoint& p) {
  for (std::size_t s = 0; s < d.sites.size(); ++s)
    if (d.sites[s] == p) return static_cast<int>(s);
  return -1;
}

/// The column values (b, χ) of a configuration placed at the model's sites; other columns 0.
inline std::vector<double> placement_point(const mip::Model& m, const std::vector<ModuleSpec>& modules) {
  std::vector<double> x(static_cast<std::size_t>(m.lp.num_columns()), 0.0);
  for (const auto& mod : modules) {
    const int s = site_index(m.d, mod.lattice), k = option_index(m.d, mod.rotor, mod.spin);
    x[static_cast<std::size_t>(m.L.chi(s))] = 1.0;
    x[static_cast<std::size_t>(m.L.b(s, k))] = 1.0;
  }
  return x;
}

/// Fixes the binaries (b, χ) of `modules` in `solver` (every other site empty).
inline void fix_placement(const mip::Model& m, const std::vector<ModuleSpec>& modules, OsiSolverInterface& solver) {
  const std::vector<double> x = placement_point(m, modules);
  for (int s = 0; s < m.L.N; ++s) {
    solver.setColBounds(m.L.chi(s), x[static_cast<std::size_t>(m.L.chi(s))], x[static_cast<std::size_t>(m.L.chi(s))]);
    for (int k = 0; k < m.L.K; ++k)
      solver.setColBounds(m.L.b(s, k), x[static_cast<std::size_t>(m.L.b(s, k))], x[static_cast<std::size_t>(m.L.b(s, k))]);
  }
}

/// Loads m's LP relaxation into `solver` (quiet), fixes the binaries of `fixed` if given, and
/// solves it.
inline void solve_relaxation(const mip::Model& m, OsiClpSolverInterface& solver,
                             const std::vector<ModuleSpec>* fixed = nullptr) {
  m.lp.load_into(solver);
  solver.messageHandler()->setLogLevel(0);
  if (fixed) fix_placement(m, *fixed, solver);
  solver.initialSolve();
}

/// The best 4-module vehicle on the hexagon of sites (root included) under `k`, by enumeration of
/// every 4-subset containing the root (all connected through it) and every spin assignment;
/// `feasible` (if given) counts the feasible vehicles seen.
inline double hexagon_optimum(const Constraints& k, long long* feasible = nullptr) {
  const std::vector<LatticePoint> sites = hexagon();
  double best = 0.0;
  for (std::size_t i = 1; i < sites.size(); ++i)
    for (std::size_t j = i + 1; j < sites.size(); ++j)
      for (std::size_t l = j + 1; l < sites.size(); ++l) {
        EnumerationOptions e;
        e.modules = 4;
        e.positions = std::vector<LatticePoint>{sites[0], sites[i], sites[j], sites[l]};
        e.constraints = k;
        const EnumerationResult en = enumerate(e);
        if (feasible) *feasible += en.feasible;
        if (en.found) best = std::max(best, en.score.value);
      }
  return best;
}

/// Solves the LP relaxation of `lp` with the binaries of `modules` fixed; returns whether it is
/// feasible (proven optimal), with the solution in `x` if given.
inline bool feasible_with(const mip::Model& m, const mip::LinearModel& lp, const std::vector<ModuleSpec>& modules,
                          std::vector<double>* x = nullptr) {
  OsiClpSolverInterface solver;
  lp.load_into(solver);
  solver.messageHandler()->setLogLevel(0);
  fix_placement(m, modules, solver);
  solver.initialSolve();
  if (x && solver.isProvenOptimal()) x->assign(solver.getColSolution(), solver.getColSolution() + solver.getNumCols());
  return solver.isProvenOptimal();
}

/// A linear model over the columns of m's layout with the same column bounds and no rows.
inline mip::LinearModel bare_columns(const mip::Model& m) {
  mip::LinearModel lp(m.L.total);
  for (int j = 0; j < m.L.total; ++j) lp.set_bounds(j, m.lp.lower(j), m.lp.upper(j));
  return lp;
}

/// Modules at `sites` with the vertical rotor and the given spins.
inline std::vector<ModuleSpec> vertical(const std::vector<LatticePoint>& sites, const std::vector<Spin>& spins) {
  std::vector<ModuleSpec> m;
  for (std::size_t i = 0; i < sites.size(); ++i) m.push_back({sites[i], geometry::up_direction(), spins[i]});
  return m;
}

}  // namespace dodeca::optimize::mip_test
