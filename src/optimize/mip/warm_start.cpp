// The warm start of the mixed-integer model: a configuration placed in the sites, its LP point
// cut into the cones; its cuts and basis then start Cbc's root LP.
#include "warm_start.hpp"

#include <CoinTime.hpp>
#include <OsiCuts.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "cone_cuts.hpp"
#include "structural.hpp"

namespace dodeca::optimize::mip {

namespace {

/// Cut-and-resolve rounds for the LP of a warm start (binaries fixed) to reach the cones.
constexpr int kStartCutRounds = 500;
/// Wall seconds the start's LP gets at least, whatever is left of --time-limit: placing a given
/// start is set-up (like building the model, one LP with every binary fixed, milliseconds at 12
/// modules), so a short limit returns the start as the incumbent instead of losing it.
constexpr double kMinStartLpSeconds = 30.0;

/// The options of `m` (rotated `rot` times by 120° about z) at the sites, with module `root` at
/// the root; empty (and `why` set where it says more) if a module falls outside the sites or its
/// rotor is not an option.
std::vector<int> options_at_sites(const std::vector<ModuleSpec>& m, std::size_t root,
                                  const std::map<LatticePoint, int>& site_index, const std::vector<Option>& opts,
                                  std::string& why) {
  std::vector<int> option(site_index.size(), -1);
  for (const auto& x : m) {
    LatticePoint p{x.lattice[0] - m[root].lattice[0], x.lattice[1] - m[root].lattice[1],
                   x.lattice[2] - m[root].lattice[2]};
    const auto it = site_index.find(p);
    if (it == site_index.end() || option[static_cast<std::size_t>(it->second)] >= 0) return {};
    int k_on = -1;
    for (std::size_t k = 0; k < opts.size(); ++k)
      if (opts[k].rotor == x.rotor && opts[k].spin == x.spin) k_on = static_cast<int>(k);
    if (k_on < 0) {
      why = "start: rotor " + std::to_string(x.rotor) + " is not among the model's rotor options";
      return {};
    }
    option[static_cast<std::size_t>(it->second)] = k_on;
  }
  return option;
}

/// The symmetry-breaking rows (add_symmetry_rows) at a placement.
bool satisfies_symmetry_rows(const std::vector<LatticePoint>& sites, const std::vector<int>& option) {
  long long t1 = 0, t2 = 0;
  for (std::size_t s = 0; s < sites.size(); ++s)
    if (option[s] >= 0) {
      t1 += sites[s][0] - sites[s][1];
      t2 += sites[s][0] - sites[s][2];
    }
  return t1 >= 0 && t2 >= 0;
}

/// The LP of the model with the start's binaries (and layer binaries) fixed.
void fix_binaries(const Model& m, const StartPlacement& placement, OsiClpSolverInterface& lp) {
  const Layout& L = m.L;
  for (int s = 0; s < L.N; ++s) {
    const int k_on = placement.option[static_cast<std::size_t>(s)];
    lp.setColBounds(L.chi(s), k_on >= 0 ? 1.0 : 0.0, k_on >= 0 ? 1.0 : 0.0);
    for (int k = 0; k < L.K; ++k) lp.setColBounds(L.b(s, k), k == k_on ? 1.0 : 0.0, k == k_on ? 1.0 : 0.0);
  }
  for (const auto& [layer, col] : m.layer_cols) {
    bool used = false;
    for (int s = 0; s < L.N; ++s)
      used = used || (placement.option[static_cast<std::size_t>(s)] >= 0 &&
                      geometry::layer_of(m.d.sites[static_cast<std::size_t>(s)]) == layer);
    lp.setColBounds(col, used ? 1.0 : 0.0, used ? 1.0 : 0.0);
  }
}

/// ‖K⁺c‖/λ − 1 of the placement itself (the LP may be infeasible for it: box |ŵ| ≤ 1); +inf for
/// a mechanism, 0 without the structural constraint.
double deflection_excess(const Model& m, const StartPlacement& placement, const ModuleParams& params) {
  if (!m.L.st) return 0.0;
  std::vector<std::optional<ModuleSpec>> at_sites(static_cast<std::size_t>(m.L.N));
  for (int s = 0; s < m.L.N; ++s)
    if (const int k_on = placement.option[static_cast<std::size_t>(s)]; k_on >= 0)
      at_sites[static_cast<std::size_t>(s)] = ModuleSpec{m.d.sites[static_cast<std::size_t>(s)],
                                                         m.d.opts[static_cast<std::size_t>(k_on)].rotor,
                                                         m.d.opts[static_cast<std::size_t>(k_on)].spin};
  const double d = placement_deflection(m.L.st->ext, at_sites, params);
  return std::isfinite(d) ? d / m.L.st->lambda - 1.0 : kInf;
}

/// Tangent cuts and re-solves until the LP point lies in the cones (or no cut is found); the
/// cuts are collected in `kept`.
void cut_into_cones(const Model& m, double tol, OsiClpSolverInterface& lp, std::vector<OsiRowCut>& kept) {
  ConeCuts at(m.L, m.d.u_min, m.d.u_max, tol);
  for (int round = 0; round < kStartCutRounds && lp.isProvenOptimal(); ++round) {
    if (cone_violation(m.L, lp.getColSolution(), m.d.u_min, m.d.u_max) <= tol) break;
    OsiCuts cs;
    at.generate_at(lp.getColSolution(), cs);
    if (cs.sizeRowCuts() == 0) break;
    std::vector<const OsiRowCut*> rows;
    for (int i = 0; i < cs.sizeRowCuts(); ++i) {
      kept.push_back(cs.rowCut(i));
      rows.push_back(cs.rowCutPtr(i));
    }
    lp.applyRowCuts(static_cast<int>(rows.size()), rows.data());
    lp.resolve();
  }
}

}  // namespace

std::string place_start(const std::vector<ModuleSpec>& start, const std::vector<LatticePoint>& sites,
                        const std::vector<Option>& opts, bool symmetry_rows, StartPlacement& placement) {
  std::map<LatticePoint, int> site_index;
  for (std::size_t s = 0; s < sites.size(); ++s) site_index[sites[s]] = static_cast<int>(s);
  std::string why = "start: no module can be the root with all modules inside the " + std::to_string(sites.size()) +
                    " sites";
  for (int rot = 0; rot < (symmetry_rows ? 3 : 1); ++rot) {
    std::vector<ModuleSpec> m = start;
    for (auto& x : m)
      for (int t = 0; t < rot; ++t) {
        x.lattice = geometry::rotate_120_about_z(x.lattice);
        x.rotor = geometry::rotate_rotor_120_about_z(x.rotor);
      }
    for (std::size_t root = 0; root < m.size(); ++root) {
      std::vector<int> option = options_at_sites(m, root, site_index, opts, why);
      if (option.empty()) continue;
      if (symmetry_rows && !satisfies_symmetry_rows(sites, option)) {
        why = "start: no placement satisfies the symmetry-breaking rows";
        continue;
      }
      placement.option = option;
      placement.root_module = static_cast<int>(root);
      placement.rotation = rot;
      return {};
    }
  }
  return why;
}

WarmStart warm_start(const Model& m, const OsiClpSolverInterface& solver, const std::vector<ModuleSpec>& start,
                     const MipOptions& o, const ModuleParams& params, double seconds, const std::string& site_note) {
  WarmStart ws;
  StartPlacement placement;
  ws.message = place_start(start, m.d.sites, m.d.opts, m.symmetry_rows, placement);
  if (!ws.message.empty()) {
    ws.message = site_note + ws.message;
    return ws;
  }
  OsiClpSolverInterface lp(solver);
  lp.messageHandler()->setLogLevel(0);
  lp.getModelPtr()->setMaximumWallSeconds(CoinWallclockTime() + std::max(kMinStartLpSeconds, seconds));
  fix_binaries(m, placement, lp);
  lp.initialSolve();
  // Structural constraint at the start's binaries: decided exactly by its deflection.
  const double excess = deflection_excess(m, placement, params);
  std::vector<OsiRowCut> kept;
  if (excess <= o.deflection_violation) cut_into_cones(m, o.cone_violation, lp, kept);
  if (excess > o.deflection_violation) {
    std::ostringstream os;
    os << "start: its hover deflection " << (1.0 + excess) * m.L.st->lambda << " m exceeds max_hover_deflection "
       << m.L.st->lambda << " m";
    ws.message = os.str();
  } else if (!lp.isProvenOptimal()) {
    ws.message = lp.isIterationLimitReached()
                     ? "start: the LP with the start's binaries did not finish within its time"
                     : "start: the model has no point with the start's binaries (" +
                           std::string(lp.isProvenPrimalInfeasible() ? "infeasible" : "LP failed") +
                           "; e.g. a wake row, or force-allocation entries beyond force_big_m)";
  } else if (cone_violation(m.L, lp.getColSolution(), m.d.u_min, m.d.u_max) > o.cone_violation) {
    ws.message = "start: the cone cuts did not converge at the start";
  } else {
    ws.used = true;
    ws.x.assign(lp.getColSolution(), lp.getColSolution() + lp.getNumCols());
    ws.cuts = std::move(kept);
    // The start's basis is primal feasible for the relaxation (same rows; its binaries sit at
    // bounds), so the root LP starts from it with the primal simplex.
    ws.basis.reset(lp.getWarmStart());
    ws.message = site_note + "start placed with module " + std::to_string(placement.root_module) + " at the root" +
                 (placement.rotation ? ", rotated " + std::to_string(120 * placement.rotation) + " deg" : "") +
                 ": model value " + std::to_string(ws.x[static_cast<std::size_t>(m.L.r)]);
  }
  return ws;
}

void apply_warm_start(const WarmStart& ws, OsiClpSolverInterface& solver) {
  std::vector<const OsiRowCut*> rows;
  for (const auto& c : ws.cuts) rows.push_back(&c);
  solver.applyRowCuts(static_cast<int>(rows.size()), rows.data());
  solver.setWarmStart(ws.basis.get());
}

}  // namespace dodeca::optimize::mip
