// The structural constraint eqs. (40)-(44) as rows of the mixed-integer model (docs/optimize.md,
// "Structural constraint"): K w = c with K = Σ χ_x k_x (eq. 42) over the extended joint list J_V
// (eq. 41), products χ_x (k_x w) linearised by big-M, ‖w‖ ≤ λ by tangent cuts
// (ConeCuts::structural_cut). Scaled: ŵ = w/λ, loads / c_ref (see Structural).
#include <algorithm>

#include "structural.hpp"

namespace dodeca::optimize::mip {

namespace {

/// The row groups share the scaled stiffness, its big-M bounds and which sites hold each joint.
class StructuralRows {
 public:
  StructuralRows(const Layout& L, const ModelData& d, const Structural& st, bool copies)
      : L_(L), d_(d), st_(st), copies_(copies), joint_sites_(static_cast<std::size_t>(st.nj)) {
    kh_ = st.ext.module_stiffness * (st.lambda / st.load_ref);
    // M̂_l = Σ_j |k̂_D[l, j]| = λ Σ_j |k_D[l, j]|/c_ref (valid since |ŵ_j| ≤ ‖ŵ‖ ≤ 1).
    Mhat_ = kh_.cwiseAbs().rowwise().sum();
    for (int s = 0; s < L.N; ++s)
      for (int j : st.ext.site_joints[static_cast<std::size_t>(s)]) joint_sites_[static_cast<std::size_t>(j)].push_back(s);
  }

  /// With copies, a joint of a single site x needs none: ŵ_j vanishes unless χ_x = 1 (the rows
  /// |ŵ_j| ≤ Σ_{s ∋ j} χ_s of add_range_rows), so χ_x ŵ_j = ŵ_j. Only the joints shared by
  /// neighbouring sites (the connection joints) get copies.
  bool own_joint(int s, int l) const {
    const int j = st_.ext.site_joints[static_cast<std::size_t>(s)][static_cast<std::size_t>(l / kJointDofs)];
    return copies_ && joint_sites_[static_cast<std::size_t>(j)].size() == 1;
  }

  /// The ŵ columns (box 1), then the per-site columns of the sites that may be empty.
  void add_columns(LinearModel& lp) const {
    for (int j = 0; j < kJointDofs * st_.nj; ++j) lp.add_column(-1.0, 1.0);
    for (int s = 0; s < L_.N; ++s)
      for (int l = 0; l < kModuleDofs && st_.y0[static_cast<std::size_t>(s)] >= 0; ++l) {
        const double bound = own_joint(s, l) ? 0.0 : copies_ ? 1.0 : Mhat_(l);  // unused copies fixed at 0
        lp.add_column(-bound, bound);
      }
  }

  /// Deviation (default, `deflection_copies`): the product is linearised one step earlier,
  /// χ_x k_x w = k_x (χ_x w), with per-site copies ŵ_x of ŵ on x's joints:
  /// |ŵ_{x,l} − ŵ_{J(l)}| ≤ 1 − χ_x, |ŵ_{x,l}| ≤ χ_x (M = λ, i.e. 1 scaled, instead of
  /// λ Σ|k|: the stiffness stays out of the big-M rows; measured much faster in Clp).
  void add_copy_rows(LinearModel& lp) const {
    for (int s = 0; s < L_.N; ++s) {
      if (st_.y0[static_cast<std::size_t>(s)] < 0) continue;
      for (int l = 0; l < kModuleDofs; ++l) {
        if (own_joint(s, l)) continue;
        const int jw = wv(s, l);
        lp.add_row({{st_.y(s, l), 1.0}, {jw, -1.0}, {L_.chi(s), 1.0}}, -kInf, 1.0);
        lp.add_row({{st_.y(s, l), 1.0}, {jw, -1.0}, {L_.chi(s), -1.0}}, -1.0, kInf);
        lp.add_row({{st_.y(s, l), 1.0}, {L_.chi(s), -1.0}}, -kInf, 0.0);
        lp.add_row({{st_.y(s, l), 1.0}, {L_.chi(s), 1.0}}, 0.0, kInf);
      }
    }
  }

  /// The products: |ŷ_{x,l} − (k̂_x ŵ)_l| ≤ M̂_l (1 − χ_x),  |ŷ_{x,l}| ≤ M̂_l χ_x.
  void add_product_rows(LinearModel& lp) const {
    for (int s = 0; s < L_.N; ++s) {
      if (st_.y0[static_cast<std::size_t>(s)] < 0) continue;
      for (int l = 0; l < kModuleDofs; ++l) {
        Terms t{{st_.y(s, l), 1.0}};
        for (int b = 0; b < kModuleDofs; ++b)
          if (kh_(l, b) != 0.0) t.push_back({wv(s, b), -kh_(l, b)});
        auto up = t, lo = t;
        up.push_back({L_.chi(s), Mhat_(l)});
        lo.push_back({L_.chi(s), -Mhat_(l)});
        lp.add_row(up, -kInf, Mhat_(l));
        lp.add_row(lo, -Mhat_(l), kInf);
        lp.add_row({{st_.y(s, l), 1.0}, {L_.chi(s), -Mhat_(l)}}, -kInf, 0.0);
        lp.add_row({{st_.y(s, l), 1.0}, {L_.chi(s), Mhat_(l)}}, 0.0, kInf);
      }
    }
  }

  /// Σ_{x ∋ d} ŷ_{x,d} = c_d/c_ref, c_d linear in w_{s,k} and χ_s (the hover load).
  /// The 6 balance rows of one joint of the root (always occupied) are left out: at integral
  /// points they are implied by the others and the hover rows (net force and moment of c zero),
  /// by the argument of compliance_solver.hpp (a residual vanishing outside one joint and
  /// orthogonal to the rigid modes vanishes); kept, they make the equality system exactly rank
  /// deficient, which Clp's simplex handles badly (repeated refactorisations, measured).
  void add_balance_rows(LinearModel& lp) const {
    std::vector<Terms> bal(static_cast<std::size_t>(kJointDofs * st_.nj));
    for (int s = 0; s < L_.N; ++s) {
      const auto& J = st_.ext.site_joints[static_cast<std::size_t>(s)];
      for (int g = 0; g < geometry::kNumVertices; ++g)
        for (int cc = 0; cc < kJointDofs; ++cc)
          add_balance_terms(s, kJointDofs * g + cc, bal[static_cast<std::size_t>(kJointDofs * J[static_cast<std::size_t>(g)] + cc)]);
    }
    const int pinned = st_.ext.site_joints[static_cast<std::size_t>(d_.root)][0];
    for (std::size_t dof = 0; dof < bal.size(); ++dof)
      if (static_cast<int>(dof) / kJointDofs != pinned) lp.add_row(bal[dof], 0.0, 0.0);
  }

  /// ŵ ∈ range(K) (the min-norm solution, eq. 23's K⁺): ŵ vanishes on the joints of empty sites,
  /// |ŵ_{j,c}| ≤ Σ_{s ∋ j} χ_s, and is orthogonal to the rigid modes (eq. 21) of the occupied
  /// joints, Σ_j s_j = 0 and Σ_j (p_j × s_j + r_j) = 0 (the empty joints add nothing). At an
  /// integral point ŵ is then unique, ŵ = K⁺c/λ, so the LP's ŵ is the exact one and tangent
  /// cuts at fractional points do not chase null-space components.
  void add_range_rows(LinearModel& lp) const {
    for (int j = 0; j < st_.nj; ++j) {
      bool always = false;
      for (int s : joint_sites_[static_cast<std::size_t>(j)]) always = always || st_.y0[static_cast<std::size_t>(s)] < 0;
      if (always) continue;
      for (int cc = 0; cc < kJointDofs; ++cc) {
        Terms up{{st_.wv(j, cc), 1.0}}, lo{{st_.wv(j, cc), 1.0}};
        for (int s : joint_sites_[static_cast<std::size_t>(j)]) {
          up.push_back({L_.chi(s), -1.0});
          lo.push_back({L_.chi(s), 1.0});
        }
        lp.add_row(up, -kInf, 0.0);
        lp.add_row(lo, 0.0, kInf);
      }
    }
    for (int k = 0; k < 3; ++k) {
      Terms tr, rot;
      for (int j = 0; j < st_.nj; ++j) {
        const Vector3& p = st_.ext.joints_m[static_cast<std::size_t>(j)];
        tr.push_back({st_.wv(j, k), 1.0});
        // (p × s)_k = p_{k+1} s_{k+2} − p_{k+2} s_{k+1}.
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        rot.push_back({st_.wv(j, k2), p(k1)});
        rot.push_back({st_.wv(j, k1), -p(k2)});
        rot.push_back({st_.wv(j, 3 + k), 1.0});
      }
      lp.add_row(tr, 0.0, 0.0);
      lp.add_row(rot, 0.0, 0.0);
    }
  }

 private:
  /// Column of ŵ at DOF l of site s (joint J(l), component l mod 6).
  int wv(int s, int l) const {
    const auto& J = st_.ext.site_joints[static_cast<std::size_t>(s)];
    return st_.wv(J[static_cast<std::size_t>(l / kJointDofs)], l % kJointDofs);
  }

  /// The terms of site s in the balance row of its DOF l: its stiffness terms and its load.
  void add_balance_terms(int s, int l, Terms& t) const {
    const double cs = 1.0 / st_.load_ref;
    const double share = 1.0 / geometry::kNumVertices;
    const int cc = l % kJointDofs;
    if (st_.y0[static_cast<std::size_t>(s)] >= 0 && !copies_) {
      t.push_back({st_.y(s, l), 1.0});
    } else if (st_.y0[static_cast<std::size_t>(s)] >= 0) {
      for (int b = 0; b < kModuleDofs; ++b)
        if (kh_(l, b) != 0.0) t.push_back({own_joint(s, b) ? wv(s, b) : st_.y(s, b), kh_(l, b)});
    } else {
      for (int b = 0; b < kModuleDofs; ++b)
        if (kh_(l, b) != 0.0) t.push_back({wv(s, b), kh_(l, b)});
    }
    for (int k = 0; k < L_.K; ++k) {
      const Vector3& eta = st_.eta[static_cast<std::size_t>(k)];
      const double a = cc < 3 ? st_.k_th * eta(cc) : st_.k_to * st_.eps[static_cast<std::size_t>(k)] * eta(cc - 3);
      t.push_back({L_.w(s, k), -cs * share * a});
    }
    if (cc == 2) t.push_back({L_.chi(s), cs * share * st_.weight});
  }

  const Layout& L_;
  const ModelData& d_;
  const Structural& st_;
  bool copies_;
  MatrixX kh_;     ///< k̂_D = λ k_D / c_ref
  VectorX Mhat_;   ///< M̂_l
  std::vector<std::vector<int>> joint_sites_;  ///< sites holding each joint of J_V
};

/// The constraint's data; ŵ starts at the model's next column, the per-site columns after it.
std::shared_ptr<Structural> make_structural(const Layout& L, const ModelData& d, const MipOptions& o,
                                            const ModuleParams& params, const LinearModel& lp) {
  auto st = std::make_shared<Structural>();
  st->lambda = o.max_hover_deflection;
  st->ext = extended_joint_list(d.sites, params);
  st->nj = static_cast<int>(st->ext.joints_m.size());
  st->load_ref = params.mass_kg * kGravity / geometry::kNumVertices;
  st->k_th = d.k_th;
  st->k_to = d.k_to;
  st->weight = params.mass_kg * kGravity;
  st->tol = o.deflection_violation;
  st->fractional_tol = o.fractional_deflection_violation;
  for (int k = 0; k < L.K; ++k) {
    st->eta.push_back(d.eta(k));
    st->eps.push_back(spin_sign(d.opts[static_cast<std::size_t>(k)].spin));
  }
  st->wv0 = lp.num_columns();
  int next_col = st->wv0 + kJointDofs * st->nj;
  for (int s = 0; s < L.N; ++s) {
    const bool always = lp.lower(L.chi(s)) >= 1.0;
    st->y0.push_back(always ? -1 : next_col);
    if (!always) next_col += kModuleDofs;
  }
  st->fixed_placement = std::all_of(st->y0.begin(), st->y0.end(), [](int c0) { return c0 < 0; });
  return st;
}

}  // namespace

std::shared_ptr<const Structural> add_structural_rows(const Layout& L, const ModelData& d, const MipOptions& o,
                                                      const ModuleParams& params, LinearModel& lp) {
  const std::shared_ptr<Structural> st = make_structural(L, d, o, params, lp);
  const StructuralRows rows(L, d, *st, o.deflection_copies);
  rows.add_columns(lp);
  if (o.deflection_copies)
    rows.add_copy_rows(lp);
  else
    rows.add_product_rows(lp);
  rows.add_balance_rows(lp);
  rows.add_range_rows(lp);
  return st;
}

}  // namespace dodeca::optimize::mip
