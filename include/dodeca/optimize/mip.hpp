#pragma once
/// @file The mixed-integer model of Section V (Program V.1 and variants), solved with Cbc.
///
/// Model (docs/optimize.md has the full derivation):
///  - sites V: the graph G_k of Definition V.2 around the root 0 (k = `graph_radius`), or a
///    given site list; the root is occupied and is the flow sink (translation symmetry broken);
///  - binaries b_{x,(η,ε)} for site x, rotor η among the allowed ones and spin ε; the placement
///    χ_x = Σ b (eqs. 32–33 with the products χ^po χ^pd written as one binary), Σ χ_x = n;
///  - connectivity by the single-commodity flow of eqs. (35)–(37), with γ = the root;
///  - wake exclusion eq. (38): χ_x + Σ_{η: x in the wake of (y, η)} b_{y,η,·} ≤ 1;
///  - hover with a uniform input ū (variable): k_th Σ η w = t^h_force, torque balance
///    Σ (k_to ε η + k_th x × η) w + z × t^h_force = 0 with w_{x,k} = ū b_{x,k} (big-M) and
///    z = −(1/n) Σ x χ_x (eq. 34 with n fixed), so every constraint is linear;
///  - M_tt C = H by Fact V.2 with the z-terms moved to the right-hand side:
///    M_tt(z) C = M_tt(0) C + [0; [z]× M_th C], so the torque columns satisfy M_tt(0) C_τ = E_τ
///    (z-free) and the force columns M_th C_f = E_f, M_to(0) C_f = −[z]× E_f; products b·C are
///    linearised by big-M with the exact aggregation Σ_k q_{x,k} = c_x;
///  - the cones of Program V.1 (Program III.3 with Q = S, u^h = ū 1) in the scaled variables
///    D_τ = r C_τ: M_tt(0) D_τ = r E_τ, maximise r; per option (perspective formulation)
///    ‖q_{x,k}‖ ≤ w_{x,k} − u_min b_{x,k}, ‖q_{x,k}‖ ≤ u_max b_{x,k} − w_{x,k} (at b = 1:
///    ‖d_x‖ ≤ ū − u_min, ‖d_x‖ ≤ u_max − ū). The cones are outer-approximated: a fixed polyhedron
///    at the start, then tangent cuts from a CglCutGenerator inside the one branch and bound
///    (solver type 4 with mustCallAgain: integral nodes are re-solved with their cuts; candidate
///    incumbents outside a cone are killed and cut off globally);
///  - optional structural constraint eqs. (40)–(44) (`max_hover_deflection` λ): K w = c over the
///    extended joint list J_V with K = Σ χ_x k_x, c the hover load at ū, ‖w‖ ≤ λ by tangent cuts,
///    decided exactly at integral points by the cut at K⁺c (docs/optimize.md);
///  - an optional warm start (`start`), placed with a module at the root.
///  - symmetry breaking for the 120° rotation about z: Σ i χ ≥ Σ j χ, Σ i χ ≥ Σ k χ.
/// Restrictions (stated in docs/optimize.md): the torque objective only; u^h uniform; DOF 6 (H = I) or 4 (H the projector on f_z and torques, which
/// forces vertical rotors); force allocation entries bounded by `force_big_m`.

#include <Eigen/SparseCore>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dodeca/optimize/search.hpp"

namespace dodeca::optimize {

struct MipOptions {
  int modules = 12;
  Objective objective = Objective::kTorque;
  Constraints constraints;        ///< hover is forced to HoverMode::kUniform
  ScoreOptions score;
  /// Sites: G_k with k = graph_radius (−1: ⌊n/2⌋ as Fact V.1), or the given list (must contain
  /// the origin). With `fixed_positions` every site is occupied (n = number of sites).
  int graph_radius = -1;
  std::optional<std::vector<LatticePoint>> sites;
  bool fixed_positions = false;
  /// Refuse models with more sites than this (the model grows as sites × rotors × spins).
  int max_sites = 200;
  double time_limit = 60.0;       ///< seconds (Cbc maximumSeconds)
  /// Branch-and-bound nodes after which Cbc stops (status kLimit unless it finished); 0: none. A
  /// machine-independent budget (the time limit is not).
  long long node_limit = 0;
  /// symmetric_start stops after this many samples (0: only its time share); machine-independent.
  long long symmetric_samples = 0;
  /// Requested cancellation stops Cbc at its next event (between nodes and cut passes; a single
  /// LP cannot be interrupted); the incumbent so far is returned with status kInterrupted.
  CancelToken cancel;
  /// Validated but not passed to Cbc: its threaded tree search aborts with lazy cuts (src/optimize/mip/cbc_run.cpp).
  int threads = 1;
  /// Bound on |C_f| entries (force columns), in units of 1/k_th: 6DOF vehicles whose force
  /// allocation needs larger entries are outside the model.
  double force_big_m = 10.0;
  /// Directions (6..26) of the initial polyhedral outer approximation of each site cone.
  int initial_cone_directions = 26;
  /// Perspective formulation: the cones also per option, ‖q_{s,k}‖ ≤ w_{s,k} − u_min b_{s,k} and
  /// ‖q_{s,k}‖ ≤ u_max b_{s,k} − w_{s,k} (the convex hull of each site's disjunction; a much
  /// tighter relaxation than the big-M rows |q| ≤ M_d b alone).
  bool perspective = true;
  /// Directions (6..26) of the initial outer approximation of each option cone.
  int initial_option_directions = 6;
  /// Cut generator: add a tangent cut when a cone is violated by more than this (relative).
  double cone_violation = 1e-7;
  /// At LP points with a fractional binary only violations above this are cut (the cuts there
  /// only tighten the bound; exactness is needed at integral points, where `cone_violation`
  /// applies). Avoids thousands of shallow cut passes at the root.
  double fractional_cone_violation = 1e-3;
  /// Cut passes of the root loop run before Cbc (0: off): tangent cuts at the root LP's point,
  /// added as rows and re-solved by Clp's primal values pass, until no cone is violated by more
  /// than `fractional_cone_violation` (src/optimize/mip/root_cuts.cpp). Every pass's LP value is
  /// a bound; Cbc then starts from the refined LP.
  int root_cut_passes = 400;
  /// An incumbent (optional) to warm-start Cbc, e.g. the best of a search.
  std::optional<std::vector<ModuleSpec>> start;
  /// symmetric_start: keep only samples inside the site set (otherwise the model's sites are
  /// extended by the start's, see solve_mip).
  bool start_must_fit = false;
  bool symmetry_breaking = true;
  /// λ of the structural constraint eqs. (40)–(44), metres: ‖K⁺c‖₂ ≤ λ with K the stiffness of
  /// the placed modules (eq. 42) and c their hover load at u^h = ū 1 (the loads of
  /// structure::module_joint_loads). 0 = off (default). Formulated as K w = c, ‖w‖₂ ≤ λ (eqs.
  /// 43–44) with big-M products χ_x k_x w and tangent cuts for the cone (docs/optimize.md).
  double max_hover_deflection = 0.0;
  /// Cut generator, structural cone ‖ŵ‖ ≤ 1 (ŵ = w/λ): cut at integral points when the exact
  /// ‖K⁺c‖/λ exceeds 1 by more than this, at fractional ones (only with every site occupied, where
  /// ŵ is unique) when the LP's ‖ŵ‖ exceeds 1 by more than `fractional_deflection_violation`.
  double deflection_violation = 1e-7;
  double fractional_deflection_violation = 1e-3;
  /// Linearise χ_x (k_x w) as k_x (χ_x w) with per-site copies of w on x's joints (big-M λ)
  /// instead of products y_{x,d} = χ_x (k_x w)_d with big-M λ Σ_j |k_x[d, j]| (the stiffness then
  /// sits in the big-M rows; much slower in Clp, measured in bench/README.md). Same integer points.
  bool deflection_copies = true;
  [[nodiscard]] std::string validate() const;
};

struct MipResult {
  SolveStatus status = SolveStatus::kFailure;  ///< kOptimal, kFeasible/kLimit, kInfeasible
  std::string message;
  bool found = false;
  std::vector<ModuleSpec> best;
  double model_value = 0.0;  ///< the model's r of the incumbent (outer approximation)
  Score score;               ///< exact score of `best` outside the model (u^h uniform)
  bool has_bound = false;    ///< false when time ran out before the root LP was solved
  double bound = 0.0;        ///< proven upper bound on the optimum (objective units), if has_bound
  double gap = 0.0;          ///< (bound − score.value) / score.value, if has_bound
  double seconds = 0.0;
  long long nodes = 0;
  int sites = 0;
  int rows = 0;
  int columns = 0;
  int cuts_added = 0;
  int root_cut_passes = 0;   ///< passes of the root loop before Cbc (their cuts are in cuts_added)
  double root_lp_bound = 0.0;  ///< the root LP's value before those passes (has_bound permitting)
  /// Largest cone violation of Cbc's final solution, relative to u_max − u_min (outer approximation).
  double cone_violation = 0.0;
  bool start_used = false;          ///< the warm start was placed and passed to Cbc
  double start_model_value = 0.0;   ///< its model value r
  std::string start_message;        ///< how the start was placed, or why it was skipped
  int rejected = 0;  ///< candidate incumbents Cbc proposed outside a cone (killed, cut off globally)
  /// With `max_hover_deflection` > 0 and a configuration found: ‖K⁺c‖₂ (m) of `best` recomputed
  /// by the structure library on its own frame (build_frame, CompliancePseudoInverse, c =
  /// module_joint_loads at u = ū 1), and the model's value (its extended joint list J_V and
  /// module stiffness k_x, eqs. 41–42). Compared as norms (the joint orderings differ).
  bool has_hover_deflection = false;
  double hover_deflection = 0.0;
  double model_hover_deflection = 0.0;
};

/// The model's structural data (eqs. 41–42): the extended joint list J_V of a site set (module
/// vertices x + g, g ∈ V^D, coincident ones merged, numbered in order of first appearance, sites
/// in the given order) and the stiffness k_D of one module's 30 members on its 20 vertex joints
/// (120 × 120, DOFs 6g .. 6g+5 = [s; r] as in structure/stiffness.hpp). k_x is k_D on the joints
/// of site x: member stiffness depends only on the member vector, so every site has the same k_D.
struct ExtendedJointList {
  std::vector<Vector3> joints_m;                  ///< J_V in metres (uncentred body frame)
  std::vector<std::array<int, 20>> site_joints;   ///< joint index of vertex g of site s
  MatrixX module_stiffness;                       ///< k_D (N/m, N/rad, N m/rad)
};

/// J_V and k_D of `sites` (frame in metres: inradius units × params.inradius_m, the tube section
/// of params.tube, as structure::build_frame and structure::tube_section).
[[nodiscard]] ExtendedJointList extended_joint_list(const std::vector<LatticePoint>& sites, const ModuleParams& params);

/// Σ_x χ_x k_x over the occupied sites (eq. 42) on J_V (6 |J_V| square, both triangles).
[[nodiscard]] Eigen::SparseMatrix<double> placed_stiffness(const ExtendedJointList& ext,
                                                           const std::vector<int>& occupied_sites);

/// The hover load c ∈ R^{6|J_V|} of a placement at the uniform input ū: module at site s (rotor
/// η, spin ε) puts (k_th ū η − m g e_z)/20 and k_to ε ū η/20 on each of its 20 vertex joints.
/// `placement[s]` is the module at site s or std::nullopt.
[[nodiscard]] VectorX hover_load(const ExtendedJointList& ext, const std::vector<std::optional<ModuleSpec>>& placement,
                                 const ModuleParams& params, double ubar);

/// ‖K⁺c‖₂ (m) of a configuration by the structure library (its own frame, c the module loads at
/// the uniform hover input u = ū 1, ū = n m g / (k_th Σ η_z)). NaN if the frame is a mechanism or
/// Σ η_z ≤ 0.
[[nodiscard]] double uniform_hover_deflection(const std::vector<ModuleSpec>& modules, const ModuleParams& params);

/// The site set G_k of Definition V.2 (lattice points within k hops of the origin).
[[nodiscard]] std::vector<LatticePoint> graph_sites(int k);

/// Builds and solves the model. @throws InputError for invalid options (unsupported objective,
/// dof 5, too many sites).
[[nodiscard]] MipResult solve_mip(const MipOptions& options, const ModuleParams& params = {},
                                  const ProgressCallback& progress = {});

/// A start with a uniform hover input for the MIP's restrictions, built without the search:
/// configurations symmetric under the point group C3v of the lattice about z (the 6 permutations
/// of the cubic coordinates; mirror images spin the other way). Such a configuration has a
/// vertical total force and zero torque at u^h = ū 1 (the torque is invariant under the 120°
/// rotations, so along z, and odd under the mirrors, which contain z), i.e. a uniform hover input
/// by construction. n/6 orbits of 6 modules are sampled at random (seeded) for `seconds` (and at
/// most options.symmetric_samples samples if > 0), each
/// scored exactly (validity, wake, DOF, objective); the best is returned. Empty (with the reason
/// in `note`) when n is not a multiple of 6 or no sample is valid.
[[nodiscard]] std::optional<std::vector<ModuleSpec>> symmetric_start(const MipOptions& options,
                                                                     const ModuleParams& params, double seconds,
                                                                     unsigned long long seed = 1,
                                                                     std::string* note = nullptr);

}  // namespace dodeca::optimize
