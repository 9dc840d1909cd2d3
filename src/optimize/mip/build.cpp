// The mixed-integer model of Section V assembled from its parts (Program V.1 with eqs. 32-38,
// Fact V.2 and, optionally, eqs. 40-44).
#include "build.hpp"

#include "rows.hpp"
#include "structural.hpp"

namespace dodeca::optimize::mip {

namespace {

/// Bounds of the columns of the layout and the objective (maximise r).
void set_column_bounds(const Model& m, bool fixed_positions, LinearModel& lp) {
  const Layout& L = m.L;
  const ModelData& d = m.d;
  for (int s = 0; s < L.N; ++s) {
    for (int k = 0; k < L.K; ++k) {
      lp.set_bounds(L.b(s, k), 0, 1);
      lp.set_bounds(L.w(s, k), 0, d.u_max);
      for (int cc = 0; cc < 3; ++cc) lp.set_bounds(L.q(s, k, cc), -d.Md, d.Md);
      for (int cc = 0; cc < L.fcols; ++cc) lp.set_bounds(L.p(s, k, cc), -d.Mf, d.Mf);
    }
    lp.set_bounds(L.chi(s), s == d.root ? 1 : 0, 1);
    lp.set_bounds(L.ws(s), 0, d.u_max);
    for (int cc = 0; cc < 3; ++cc) lp.set_bounds(L.d(s, cc), -d.Md, d.Md);
  }
  if (fixed_positions)
    for (int s = 0; s < L.N; ++s) lp.set_bounds(L.chi(s), 1, 1);
  for (std::size_t a = 0; a < L.arcs.size(); ++a) lp.set_bounds(L.flow(static_cast<int>(a)), 0, d.n - 1);
  lp.set_bounds(L.ubar, d.u_min, d.u_max);
  lp.set_bounds(L.r, 0, kInf);
  lp.set_cost(L.r, -1.0);  // maximise r
}

}  // namespace

Model build_model(const MipOptions& o, const ModuleParams& params, const SiteSet& sites, std::vector<int> rotors) {
  Model m;
  m.d = make_model_data(o, params, sites.points, std::move(rotors));
  m.L = make_layout(m.d.sites, static_cast<int>(m.d.opts.size()), o.modules, o.constraints.dof, o.perspective);
  const Layout& L = m.L;
  LinearModel& lp = m.lp;
  lp = LinearModel(L.total);
  set_column_bounds(m, o.fixed_positions, lp);
  add_placement_rows(L, lp);
  add_flow_rows(L, m.d.root, lp);
  if (o.constraints.wake) add_wake_rows(L, m.d, o.constraints.wake_disc_radius_m, lp);
  if (o.constraints.max_layers > 0) m.layer_cols = add_layer_rows(L, m.d, o.constraints.max_layers, lp);
  m.integer_end = lp.num_columns();
  if (o.max_hover_deflection > 0.0) m.L.st = add_structural_rows(L, m.d, o, params, lp);
  add_hover_rows(L, m.d, lp);
  add_torque_allocation_rows(L, m.d, lp);
  add_force_allocation_rows(L, m.d, lp);
  add_initial_cone_rows(L, m.d, o.initial_cone_directions, o.initial_option_directions, lp);
  m.symmetry_rows = o.symmetry_breaking && add_symmetry_rows(L, m.d, lp);
  return m;
}

void load_model(const Model& m, OsiClpSolverInterface& solver) {
  m.lp.load_into(solver);
  for (int s = 0; s < m.L.N; ++s)
    for (int k = 0; k < m.L.K; ++k) solver.setInteger(m.L.b(s, k));
  for (int j = m.L.total; j < m.integer_end; ++j) solver.setInteger(j);
  solver.messageHandler()->setLogLevel(0);
  if (m.L.st) solver.getModelPtr()->scaling(kStructuralScaling);
}

}  // namespace dodeca::optimize::mip
