#include "dodeca/api/structure.hpp"

#include <cmath>
#include <limits>

#include "dodeca/api/json.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/status.hpp"
#include "dodeca/render/frame_render.hpp"
#include "dodeca/structure/load_cases.hpp"

namespace dodeca::api {

using namespace dodeca::structure;

FrameFields fields_for_forces(const FrameAnalysis& fa, const VectorX& forces) {
  const int nj = fa.num_joints();
  const MatrixX v = fa.displacements(fa.forces_to_load(forces));
  FrameFields f;
  f.displacement = Eigen::Map<const MatrixX>(fa.translations(v).eval().data(), 3, nj);
  f.rotation = Eigen::Map<const MatrixX>(fa.rotations(v).eval().data(), 3, nj);
  f.axial_load = fa.axial_loads(v).col(0);
  f.force = Eigen::Map<const MatrixX>(forces.data(), 3, nj);
  return f;
}

namespace {

LoadCaseFields unit_force_case(const FrameAnalysis& fa, const std::string& name, const VectorX& forces) {
  LoadCaseFields lc;
  lc.name = name;
  lc.load = fa.forces_to_load(forces).col(0);
  lc.fields = fields_for_forces(fa, forces);
  const auto& f = lc.fields;
  lc.json = {{"name", name},
             {"unit_force_norm", 1.0},
             {"max_displacement_m", f.displacement.colwise().norm().maxCoeff()},
             {"max_compression_n", std::max(0.0, -f.axial_load.minCoeff())},
             {"max_tension_n", std::max(0.0, f.axial_load.maxCoeff())}};
  return lc;
}

LoadCaseFields physical_case(const Configuration& c, const FrameAnalysis& fa, LoadCase which) {
  const LoadCaseResult h = evaluate_load_case(c, fa, which);
  const int nj = fa.num_joints();
  LoadCaseFields lc;
  lc.name = h.name;
  lc.load = h.load;
  lc.fields.displacement = h.displacement;
  lc.fields.axial_load = h.axial_load;
  lc.fields.force.resize(3, nj);
  for (int j = 0; j < nj; ++j) lc.fields.force.col(j) = h.load.segment<3>(6 * j);
  lc.json = {{"name", h.name},
             {"control_input", vector_json(h.control_input)},
             {"rigid_acceleration", vector_json(h.rigid_acceleration)},
             {"max_displacement_m", h.max_displacement_m},
             {"max_compression_n", h.max_compression_n},
             {"max_tension_n", h.max_tension_n},
             {"most_compressed_member", h.most_compressed_member},
             {"euler_critical_load_n", h.euler_critical_load_n},
             {"min_buckling_safety", num(h.min_buckling_safety)},
             {"critical_member", h.critical_member}};
  return lc;
}

}  // namespace

const Schema<StructureRequest>& structure_schema() {
  using R = StructureRequest;
  static const Schema<R> kSchema{
      "structure",
      {
          {{"load_case", "",
            "the load case turned into joint and member fields: worst (sigma2's worst-case forces, fig. 13), sigma1 "
            "(sigma1's, fig. 12), hover or full-thrust (physical loads with inertia relief and buckling safety)",
            {}, {"worst", "sigma1", "hover", "full-thrust"}, {}, ""},
           &R::load_case},
          {{"backend", "", "sparse factorisation of the stiffness matrix", {}, {"cholmod", "ldlt"}, {}, ""}, &R::backend},
          {{"balanced_only", "", "Deviation from eqs. (28)/(31): maximise over balanced force vectors only", {}, {}, {}, ""},
           &R::balanced_only},
          {{"relative", "", "also the ratios to the quadrotor (one analysis more)", {}, {}, {}, ""},
           &R::relative},
          {{"modal", "", "also the 6 lowest elastic natural frequencies and the rotor frequency at hover", {}, {}, {}, ""},
           &R::modal},
      },
      {}};
  return kSchema;
}

StructureReport structure(const Configuration& c, const StructureRequest& q) {
  if (q.load_case != "worst" && q.load_case != "sigma1" && q.load_case != "hover" && q.load_case != "full-thrust")
    throw InputError("--load-case: expected worst, sigma1, hover or full-thrust, got '" + q.load_case + "'");
  if (q.backend != "cholmod" && q.backend != "ldlt")
    throw InputError("--backend: expected cholmod or ldlt, got '" + q.backend + "'");
  StructureOptions so;
  so.balanced_forces_only = q.balanced_only;
  so.compliance.backend = q.backend == "ldlt" ? SparseBackend::kEigenLdlt : SparseBackend::kCholmod;
  so.progress = q.progress;
  so.cancel = q.cancel;
  StructureReport out;
  out.name = c.name();
  out.modules = c.size();
  out.tube = c.params().tube;
  out.request = q;
  out.backend = so.compliance.backend;
  std::shared_ptr<FrameAnalysis> fa = make_frame_analysis(c, so);
  out.analysis = fa;
  out.result = analyze(*fa, so);
  const StructureResult& r = out.result;
  if (r.status == SolveStatus::kInfeasible) throw InfeasibleError(r.message);
  const bool interrupted = r.status == SolveStatus::kInterrupted;
  if (r.status != SolveStatus::kOptimal && !interrupted) throw SolverError(r.message, r.status);
  out.sigma1_rel_quadrotor = out.sigma2_rel_quadrotor = std::numeric_limits<double>::quiet_NaN();
  // Interrupted (Ctrl-C during the member solves): σ1 and the partial σ2 are reported as they are;
  // the reference, the load case and the modal analysis are not computed.
  if (interrupted) {
    out.load_case.name = q.load_case;
    out.load_case.json = nullptr;
    return out;
  }
  if (q.relative) {
    StructureOptions ro = so;
    ro.progress = nullptr;  // the 4-module reference is instantaneous
    const StructureResult ref = analyze_structure(builtin("quadrotor", c.params()), ro);
    if (ref.status != SolveStatus::kOptimal) throw SolverError("quadrotor reference: " + ref.message, ref.status);
    out.sigma1_rel_quadrotor = r.sigma1 / ref.sigma1;
    out.sigma2_rel_quadrotor = r.sigma2 / ref.sigma2;
  }
  if (q.load_case == "worst" || q.load_case == "sigma1")
    out.load_case = unit_force_case(*fa, q.load_case, q.load_case == "worst" ? r.sigma2_forces : r.sigma1_forces);
  else
    out.load_case = physical_case(c, *fa, q.load_case == "hover" ? LoadCase::kHover : LoadCase::kFullThrust);
  if (q.modal) {
    out.modal = modal_analysis(c, *fa);
    if (out.modal->status != SolveStatus::kOptimal) throw SolverError(out.modal->message, out.modal->status);
  }
  return out;
}

nlohmann::json to_json(const StructureReport& rep) {
  const StructureResult& r = rep.result;
  const FrameAnalysis& fa = *rep.analysis;
  const auto& wm = fa.frame().members[static_cast<std::size_t>(r.worst_member)];
  const nlohmann::json worst = {{"index", r.worst_member},
                                {"module", fa.frame().member_module[static_cast<std::size_t>(r.worst_member)]},
                                {"joints", {wm[0], wm[1]}},
                                {"axial_load_per_unit_force", -r.sigma2}};
  nlohmann::json j = {
      {"name", rep.name},
      {"modules", rep.modules},
      {"joints", r.joints},
      {"members", r.members},
      {"sigma1", r.sigma1},
      {"sigma2", r.sigma2},
      {"sigma1_rel_quadrotor", num(rep.sigma1_rel_quadrotor)},
      {"sigma2_rel_quadrotor", num(rep.sigma2_rel_quadrotor)},
      {"worst_member", worst},
      {"companions",
       {{"forces_to_rotations", r.forces_to_rotations},
        {"moments_to_translations", r.moments_to_translations},
        {"moments_to_rotations", r.moments_to_rotations}}},
      {"sigma2_method", r.sigma2_method},
      {"sigma2_certified", r.sigma2_certified},
      {"balanced_forces_only", rep.request.balanced_only},
      {"units",
       {{"length", "m"},
        {"sigma1", "m/N"},
        {"sigma2", "N/N"},
        {"forces_to_rotations", "rad/N"},
        {"moments_to_translations", "m/(N m)"},
        {"moments_to_rotations", "rad/(N m)"},
        {"length_unit_m", r.length_unit_m}}},
      {"section",
       {{"area_m2", fa.section().area_m2},
        {"moment_m4", fa.section().moment_y_m4},
        {"torsion_m4", fa.section().torsion_m4},
        {"youngs_modulus_pa", fa.section().youngs_modulus_pa},
        {"shear_modulus_pa", fa.section().shear_modulus_pa}}},
      {"load_case", rep.load_case.json},
      {"solver",
       {{"name", std::string(to_string(rep.backend)) + " + spectra-lanczos"},
        {"status", to_string(r.status)},
        {"seconds", r.seconds_sigma1 + r.seconds_sigma2 + r.seconds_companions},
        {"factor_nonzeros", r.factor_nonzeros},
        {"rcond", r.rcond},
        {"pinned_joint", r.pinned_joint},
        {"lanczos_operations", r.lanczos_operations},
        {"members_solved", r.sigma2_members_solved}}},
  };
  if (r.status == SolveStatus::kInterrupted) {
    j["interrupted"] = true;  // Ctrl-C: sigma2 over the members solved (solver.members_solved)
    j["message"] = r.message;
    for (auto& [k, v] : j["companions"].items()) v = nullptr;
  }
  if (rep.modal)
    j["modal"] = {{"frequencies_hz", vector_json(rep.modal->frequencies_hz)},
                  {"hover_rotor_hz", rep.modal->hover_rotor_hz},
                  {"total_mass_kg", rep.modal->total_mass_kg}};
  return j;
}

void write_structure_files(const StructureReport& r, const std::string& picture, const std::string& vtu,
                           const std::string& frame3dd) {
  const FrameAnalysis& fa = *r.analysis;
  if (!picture.empty()) {
    render::FrameRenderOptions ro;
    ro.title = r.name + ": " + r.request.load_case + " load case (red compression, blue tension)";
    render::render_frame(picture, fa.frame(), r.load_case.fields, ro);
  }
  if (!vtu.empty()) write_vtu(vtu, fa.frame(), r.load_case.fields);
  if (!frame3dd.empty())
    write_frame3dd(frame3dd, fa.frame(), fa.section(), fa.solver().project(r.load_case.load).col(0),
                   fa.solver().pinned_joint(), r.name + " " + r.request.load_case);
}

}  // namespace dodeca::api
