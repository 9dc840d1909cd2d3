#pragma once
/// @file Internal parts of the mixed-integer model of Section V: the column layout, the linear
/// model under construction and the data every row group reads. Not installed: solve_mip
/// (solve_mip.cpp) composes the parts declared in this folder, and their unit tests call them one
/// by one.
///
/// Columns (Layout): b_{s,k} binaries (site s, option k = rotor and spin), χ_s placement, w_{s,k}
/// = ū b_{s,k} and its per-site sum ws_s, d_s = r C_τ row of site s and its per-option parts
/// q_{s,k}, the force-allocation products p_{s,k}, the flows of eqs. (35)–(36), ū and r; then
/// the layer binaries and the structural columns, appended by their row groups.

#include <CoinPackedMatrix.hpp>
#include <OsiSolverInterface.hpp>

#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/optimize/mip.hpp"

namespace dodeca::optimize::mip {

/// Osi's infinity convention (COIN_DBL_MAX is also accepted).
inline constexpr double kInf = 1e30;
/// Integrality threshold when decoding a Cbc solution.
inline constexpr double kBinaryHalf = 0.5;
/// A binary within this of 0 or 1 counts as integral (Cbc's default integer tolerance).
inline constexpr double kIntegralityTolerance = 1e-6;
/// DOFs per joint and per module (20 vertex joints).
inline constexpr int kJointDofs = 6;
inline constexpr int kModuleDofs = kJointDofs * geometry::kNumVertices;

/// One rotor/spin option of a site.
struct Option {
  int rotor;
  Spin spin;
};

struct Structural;  // structural.hpp

/// Column indices of the model.
struct Layout {
  int N = 0, K = 0;
  int n = 0;
  int fcols = 0;                  ///< number of force columns (3 for 6DOF, 1 for 4DOF)
  std::vector<int> force_axes;    ///< the force axes in range(H)
  int b0 = 0, chi0 = 0, w0 = 0, ws0 = 0, d0 = 0, q0 = 0, p0 = 0, flow0 = 0, ubar = 0, r = 0, total = 0;
  std::vector<std::array<int, 2>> arcs;  ///< directed edges (site, site)
  bool perspective = true;               ///< option cones (perspective formulation) present
  std::shared_ptr<const Structural> st;  ///< structural constraint (eqs. 43–44), or null
  int b(int s, int k) const { return b0 + s * K + k; }
  int chi(int s) const { return chi0 + s; }
  int w(int s, int k) const { return w0 + s * K + k; }
  int ws(int s) const { return ws0 + s; }
  int d(int s, int c) const { return d0 + 3 * s + c; }
  int q(int s, int k, int c) const { return q0 + (s * K + k) * 3 + c; }
  int p(int s, int k, int c) const { return p0 + (s * K + k) * fcols + c; }
  int flow(int a) const { return flow0 + a; }
};

/// The layout of `sites` (arcs: ordered pairs of neighbouring sites), `options` per site, n
/// modules and the force axes of a `dof` (6: x, y, z; 4: z).
[[nodiscard]] Layout make_layout(const std::vector<LatticePoint>& sites, int options, int n, int dof, bool perspective);

/// Linear terms (column, coefficient); repeated columns are summed when a row is added.
using Terms = std::vector<std::pair<int, double>>;

/// The LP relaxation under construction: column bounds and costs, rows lo ≤ a·x ≤ hi.
class LinearModel {
 public:
  /// `columns` columns with bounds [0, +inf) and cost 0.
  explicit LinearModel(int columns);
  void set_bounds(int j, double lo, double hi);
  void set_cost(int j, double c) { obj_[static_cast<std::size_t>(j)] = c; }
  /// Appends a column [lo, hi] with cost 0; returns its index.
  int add_column(double lo, double hi);
  /// Appends the row lo ≤ Σ a_j x_j ≤ hi (terms of one column summed, zero coefficients dropped).
  void add_row(const Terms& terms, double lo, double hi);
  [[nodiscard]] int num_rows() const { return static_cast<int>(rlb_.size()); }
  [[nodiscard]] int num_columns() const { return static_cast<int>(collb_.size()); }
  [[nodiscard]] double lower(int j) const { return collb_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] double upper(int j) const { return colub_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] const CoinPackedMatrix& matrix() const { return A_; }
  [[nodiscard]] double row_lower(int i) const { return rlb_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double row_upper(int i) const { return rub_[static_cast<std::size_t>(i)]; }
  /// Largest violation of the rows by the point x (0 when x satisfies every row).
  [[nodiscard]] double max_violation(const std::vector<double>& x) const;
  void load_into(OsiSolverInterface& solver) const;

 private:
  std::vector<double> collb_, colub_, obj_, rlb_, rub_;
  // Row ordered; extra major 1.0: the row storage doubles when full (with 0 every added row
  // re-allocates and copies the whole matrix).
  CoinPackedMatrix A_{false, 1.0, 0.0};
};

/// What the row groups read: the site set, the rotor options and the constants of the model.
struct ModelData {
  int n = 0;    ///< modules
  int dof = 6;  ///< 6 (H = I) or 4 (H the projector on f_z and torques)
  std::vector<LatticePoint> sites;  ///< sorted; contains the root (0, 0, 0)
  int root = 0;                     ///< index of the root in `sites`
  std::vector<int> rotors;          ///< allowed rotor directions
  std::vector<Option> opts;         ///< (rotor, CW), (rotor, CCW) per allowed rotor
  std::vector<Vector3> x_m;         ///< site centres (m), uncentred
  double u_min = 0.0, u_max = 0.0;
  double k_th = 0.0, k_to = 0.0;
  double weight = 0.0;  ///< W = n m g, the hover thrust
  double Md = 0.0;      ///< big-M of the torque-allocation entries, (u_max − u_min)/2
  double Mf = 0.0;      ///< big-M of the force-allocation entries, force_big_m / k_th
  /// Rotor direction η of option k.
  [[nodiscard]] const Vector3& eta(int k) const;
  /// Column a_{s,k} of M_tt(0) (eq. 39 at z = 0): [k_th η; k_to ε η + k_th x_s × η].
  [[nodiscard]] Eigen::Matrix<double, 6, 1> column(int s, int k) const;
};

/// Model data for `sites` (sorted, with the root) and the allowed `rotors`.
[[nodiscard]] ModelData make_model_data(const MipOptions& o, const ModuleParams& params,
                                        std::vector<LatticePoint> sites, std::vector<int> rotors);

/// The decoded configuration of a model point x: the option of largest b at each placed site.
[[nodiscard]] std::vector<ModuleSpec> decode(const Layout& L, const ModelData& d, const double* x);

}  // namespace dodeca::optimize::mip
