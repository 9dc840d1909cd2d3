#pragma once
/// @file Candidate sites and rotor options of the mixed-integer model (Section V.A): the graph
/// G_k of Definition V.2 (Fact V.1: k = ⌊n/2⌋ suffices), restricted to the allowed layers and
/// extended by a warm start that does not fit it. Internal (see model.hpp).

#include <string>
#include <vector>

#include "dodeca/optimize/mip.hpp"

namespace dodeca::optimize::mip {

/// The site set of a model.
struct SiteSet {
  std::vector<LatticePoint> points;  ///< sorted; contains the root (0, 0, 0)
  int root = 0;                      ///< index of the root in `points`
  std::string note;                  ///< how a warm start extended G_k, or empty
};

/// True when every module of `start` lies in `sites` after translating some module to the root
/// (and rotating by 0, 120 or 240° about z).
[[nodiscard]] bool start_fits(const std::vector<ModuleSpec>& start, const std::vector<LatticePoint>& sites);

/// `sites` extended by the positions of `start` around its most central module, each with its
/// 120° rotations about z (so a rotation-invariant set stays invariant), keeping only layers
/// within ±(max_layers − 1) of the root when max_layers > 0. Returns the number of points added.
int extend_by_start(std::vector<LatticePoint>& sites, const std::vector<ModuleSpec>& start, int max_layers);

/// The sites of the model: `o.sites` or G_k (k = graph_radius, or ⌊n/2⌋ as Fact V.1), restricted to
/// the layers within ±(max_layers − 1) of the root, extended by a start outside them (free
/// positions only), sorted. @throws InputError when there are more than `o.max_sites`.
[[nodiscard]] SiteSet candidate_sites(const MipOptions& o);

/// The rotor directions of the model: the allowed ones (default: upward_rotors()), for 4DOF only
/// the vertical one (H, the projector on f_z and the torques, forces vertical rotors). May be empty.
[[nodiscard]] std::vector<int> candidate_rotors(const Constraints& c);

}  // namespace dodeca::optimize::mip
