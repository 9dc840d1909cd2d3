#include "model.hpp"

#include <CoinPackedVector.hpp>

#include <algorithm>
#include <cmath>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::optimize::mip {

Layout make_layout(const std::vector<LatticePoint>& sites, int options, int n, int dof, bool perspective) {
  Layout L;
  L.N = static_cast<int>(sites.size());
  L.K = options;
  L.n = n;
  L.perspective = perspective;
  L.force_axes = dof == 6 ? std::vector<int>{0, 1, 2} : std::vector<int>{2};
  L.fcols = static_cast<int>(L.force_axes.size());
  for (int a = 0; a < L.N; ++a)
    for (int b = 0; b < L.N; ++b)
      if (a != b && geometry::are_neighbours(sites[static_cast<std::size_t>(a)], sites[static_cast<std::size_t>(b)]))
        L.arcs.push_back({a, b});
  int c = 0;
  L.b0 = c; c += L.N * L.K;
  L.chi0 = c; c += L.N;
  L.w0 = c; c += L.N * L.K;
  L.ws0 = c; c += L.N;
  L.d0 = c; c += 3 * L.N;
  L.q0 = c; c += 3 * L.N * L.K;
  L.p0 = c; c += L.fcols * L.N * L.K;
  L.flow0 = c; c += static_cast<int>(L.arcs.size());
  L.ubar = c++;
  L.r = c++;
  L.total = c;
  return L;
}

LinearModel::LinearModel(int columns)
    : collb_(static_cast<std::size_t>(columns), 0.0),
      colub_(static_cast<std::size_t>(columns), kInf),
      obj_(static_cast<std::size_t>(columns), 0.0) {
  A_.setDimensions(0, columns);
}

void LinearModel::set_bounds(int j, double lo, double hi) {
  collb_[static_cast<std::size_t>(j)] = lo;
  colub_[static_cast<std::size_t>(j)] = hi;
}

int LinearModel::add_column(double lo, double hi) {
  collb_.push_back(lo);
  colub_.push_back(hi);
  obj_.push_back(0.0);
  A_.setDimensions(num_rows(), num_columns());
  return num_columns() - 1;
}

void LinearModel::add_row(const Terms& terms, double lo, double hi) {
  CoinPackedVector v;
  std::map<int, double> acc;
  for (const auto& [j, a] : terms) acc[j] += a;
  for (const auto& [j, a] : acc)
    if (a != 0.0) v.insert(j, a);
  A_.appendRow(v);
  rlb_.push_back(lo);
  rub_.push_back(hi);
}

double LinearModel::max_violation(const std::vector<double>& x) const {
  double worst = 0.0;
  std::vector<double> ax(static_cast<std::size_t>(num_rows()), 0.0);
  A_.times(x.data(), ax.data());
  for (int i = 0; i < num_rows(); ++i) {
    const double a = ax[static_cast<std::size_t>(i)];
    worst = std::max({worst, row_lower(i) - a, a - row_upper(i)});
  }
  return worst;
}

void LinearModel::load_into(OsiSolverInterface& solver) const {
  CoinPackedMatrix A = A_;
  A.setDimensions(num_rows(), num_columns());
  solver.loadProblem(A, collb_.data(), colub_.data(), obj_.data(), rlb_.data(), rub_.data());
}

const Vector3& ModelData::eta(int k) const {
  return geometry::rotor_directions()[static_cast<std::size_t>(opts[static_cast<std::size_t>(k)].rotor)].eta;
}

Eigen::Matrix<double, 6, 1> ModelData::column(int s, int k) const {
  Eigen::Matrix<double, 6, 1> a;
  const Vector3& e = eta(k);
  a.head<3>() = k_th * e;
  a.tail<3>() = k_to * spin_sign(opts[static_cast<std::size_t>(k)].spin) * e + k_th * x_m[static_cast<std::size_t>(s)].cross(e);
  return a;
}

ModelData make_model_data(const MipOptions& o, const ModuleParams& params, std::vector<LatticePoint> sites,
                          std::vector<int> rotors) {
  ModelData d;
  d.n = o.modules;
  d.dof = o.constraints.dof;
  d.sites = std::move(sites);
  d.root = static_cast<int>(std::find(d.sites.begin(), d.sites.end(), LatticePoint{0, 0, 0}) - d.sites.begin());
  d.rotors = std::move(rotors);
  for (int r : d.rotors) {
    d.opts.push_back({r, Spin::kCW});
    d.opts.push_back({r, Spin::kCCW});
  }
  for (const auto& s : d.sites) d.x_m.push_back(geometry::lattice_to_body(s) * params.inradius_m);
  d.u_min = params.u_min;
  d.u_max = params.u_max;
  d.k_th = params.thrust_coefficient_n;
  d.k_to = params.torque_coefficient_nm;
  d.weight = d.n * params.mass_kg * kGravity;
  d.Md = (d.u_max - d.u_min) / 2.0;
  d.Mf = o.force_big_m / params.thrust_coefficient_n;
  return d;
}

std::vector<ModuleSpec> decode(const Layout& L, const ModelData& d, const double* x) {
  std::vector<ModuleSpec> m;
  for (int s = 0; s < L.N; ++s) {
    if (x[L.chi(s)] < kBinaryHalf) continue;
    int kbest = 0;
    for (int k = 1; k < L.K; ++k)
      if (x[L.b(s, k)] > x[L.b(s, kbest)]) kbest = k;
    m.push_back({d.sites[static_cast<std::size_t>(s)], d.opts[static_cast<std::size_t>(kbest)].rotor,
                 d.opts[static_cast<std::size_t>(kbest)].spin});
  }
  return m;
}

}  // namespace dodeca::optimize::mip
