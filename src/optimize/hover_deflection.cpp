// ‖K⁺c‖₂ of the hover load of a configuration or a candidate (eqs. 40-44), with a per-thread
// cache of frame factorisations for the search.
#include <cmath>
#include <memory>
#include <vector>

#include "candidate_model.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/optimize/scoring.hpp"
#include "dodeca/structure/indicators.hpp"
#include "dodeca/structure/load_cases.hpp"

namespace dodeca::optimize {

namespace {

/// The frame, K and its factorisation depend on the module positions (in order) and the tube
/// only, not on rotors or spins (frame.hpp): rotor, spin and swap moves of the search keep them.
/// A small per-thread cache of recent factorisations therefore serves most candidates.
struct FrameCacheEntry {
  std::vector<LatticePoint> positions;
  double inradius_m = 0.0;
  TubeParams tube;
  std::shared_ptr<const structure::FrameAnalysis> analysis;
};
/// Factorisations kept per thread (replaced round robin).
constexpr std::size_t kFrameCacheSize = 8;

bool same_frame(const FrameCacheEntry& e, const Configuration& c) {
  const TubeParams& t = c.params().tube;
  if (e.inradius_m != c.params().inradius_m || e.tube.outer_diameter_m != t.outer_diameter_m ||
      e.tube.wall_m != t.wall_m || e.tube.youngs_modulus_pa != t.youngs_modulus_pa ||
      e.tube.shear_modulus_pa != t.shear_modulus_pa || e.positions.size() != c.modules().size())
    return false;
  for (std::size_t i = 0; i < e.positions.size(); ++i)
    if (e.positions[i] != c.modules()[i].lattice) return false;
  return true;
}

std::shared_ptr<const structure::FrameAnalysis> cached_frame_analysis(const Configuration& c) {
  thread_local std::vector<FrameCacheEntry> cache;
  thread_local std::size_t next = 0;
  for (const auto& e : cache)
    if (same_frame(e, c)) return e.analysis;
  FrameCacheEntry e;
  for (const auto& m : c.modules()) e.positions.push_back(m.lattice);
  e.inradius_m = c.params().inradius_m;
  e.tube = c.params().tube;
  e.analysis = structure::make_frame_analysis(c);
  if (cache.size() < kFrameCacheSize) {
    cache.push_back(e);
  } else {
    cache[next] = e;
    next = (next + 1) % kFrameCacheSize;
  }
  return e.analysis;
}

}  // namespace

double hover_deflection(const Configuration& config, const VectorX& u) {
  if (u.size() != config.size()) return std::nan("");
  const auto fa = cached_frame_analysis(config);
  if (!fa->ok()) return std::nan("");
  return fa->displacements(structure::module_joint_loads(config, fa->frame(), u)).norm();
}

double hover_deflection(const std::vector<ModuleSpec>& modules, const ModuleParams& params, HoverMode hover) {
  const Configuration config = Configuration::create("hover-deflection", modules, params);
  const allocation::AllocationProblem ap = detail::candidate_problem(modules, params);
  if (hover == HoverMode::kMinNorm) return hover_deflection(config, dynamics::pseudo_inverse(ap.M_tt) * ap.t_h);
  const detail::UniformHover h = detail::uniform_hover(ap);
  return h.u.size() > 0 ? hover_deflection(config, h.u) : std::nan("");
}

}  // namespace dodeca::optimize
