// A warm start with a uniform hover input by symmetry (configurations invariant under C3v).
#include "symmetric_start.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "model.hpp"
#include "sites.hpp"

namespace dodeca::optimize {

namespace mip {

namespace {
/// The box |coordinate| ≤ kOrbitBox of the orbit representatives, and the angle (degrees) within
/// which an image of a rotor must be in H.
constexpr int kOrbitBox = 3;
constexpr double kOrbitAngleDeg = 1e-6;

/// Body-frame matrix of each permutation, from its action on three independent lattice points.
std::array<Matrix3, kOrbitSize> c3v_matrices() {
  const auto& perms = c3v_permutations();
  std::array<Matrix3, kOrbitSize> G;
  const std::array<LatticePoint, 3> basis{{{1, 1, 0}, {1, 0, 1}, {0, 1, 1}}};
  Matrix3 A;
  for (int i = 0; i < 3; ++i) A.col(i) = geometry::lattice_to_body(basis[static_cast<std::size_t>(i)]);
  for (std::size_t g = 0; g < perms.size(); ++g) {
    Matrix3 B;
    for (int i = 0; i < 3; ++i) {
      const auto& q = basis[static_cast<std::size_t>(i)];
      B.col(i) = geometry::lattice_to_body({q[static_cast<std::size_t>(perms[g][0])], q[static_cast<std::size_t>(perms[g][1])],
                                            q[static_cast<std::size_t>(perms[g][2])]});
    }
    G[g] = B * A.inverse();
  }
  return G;
}

/// One random C3v-symmetric configuration of n/6 orbits (seeded draw; false if two orbits overlap).
bool sample(std::mt19937_64& rng, int n, const std::vector<LatticePoint>& reps,
            const std::vector<std::array<int, kOrbitSize>>& orbits, std::vector<ModuleSpec>& m) {
  const auto& perms = c3v_permutations();
  const auto& mirror = c3v_mirrors();
  m.clear();
  std::set<LatticePoint> used;
  bool ok = true;
  for (int orbit = 0; orbit < n / kOrbitSize && ok; ++orbit) {
    const LatticePoint q = reps[rng() % reps.size()];
    const auto& ro = orbits[rng() % orbits.size()];
    const Spin spin = rng() % 2 == 0 ? Spin::kCW : Spin::kCCW;
    for (std::size_t g = 0; g < perms.size() && ok; ++g) {
      const LatticePoint p{q[static_cast<std::size_t>(perms[g][0])], q[static_cast<std::size_t>(perms[g][1])],
                           q[static_cast<std::size_t>(perms[g][2])]};
      ok = used.insert(p).second;
      const Spin sg = mirror[g] ? (spin == Spin::kCW ? Spin::kCCW : Spin::kCW) : spin;
      m.push_back({p, ro[g], sg});
    }
  }
  return ok;
}
}  // namespace

const std::array<std::array<int, 3>, kOrbitSize>& c3v_permutations() {
  static const std::array<std::array<int, 3>, kOrbitSize> perms{
      {{0, 1, 2}, {2, 0, 1}, {1, 2, 0}, {1, 0, 2}, {0, 2, 1}, {2, 1, 0}}};
  return perms;
}

const std::array<bool, kOrbitSize>& c3v_mirrors() {
  static const std::array<bool, kOrbitSize> mirror{false, false, false, true, true, true};
  return mirror;
}

std::vector<std::array<int, kOrbitSize>> rotor_orbits(const std::vector<int>& allowed) {
  const auto& H = geometry::rotor_directions();
  const std::array<Matrix3, kOrbitSize> G = c3v_matrices();
  std::vector<std::array<int, kOrbitSize>> orbits;
  for (int r : allowed) {
    std::array<int, kOrbitSize> img{};
    bool ok = true;
    for (std::size_t g = 0; g < G.size() && ok; ++g) {
      double angle = 0.0;
      img[g] = geometry::nearest_direction(G[g] * H[static_cast<std::size_t>(r)].eta, &angle);
      ok = angle <= kOrbitAngleDeg && std::find(allowed.begin(), allowed.end(), img[g]) != allowed.end();
    }
    if (ok) orbits.push_back(img);
  }
  return orbits;
}

std::vector<LatticePoint> site_orbit_representatives(int box, int max_layers) {
  // Distinct coordinates: a module on a mirror plane would have to equal its mirror image, whose
  // spin is flipped.
  std::vector<LatticePoint> reps;
  for (int i = -box; i <= box; ++i)
    for (int j = i + 1; j <= box; ++j)
      for (int k = j + 1; k <= box; ++k) {
        const LatticePoint q{i, j, k};
        if (!geometry::is_lattice_point(q)) continue;
        if (max_layers > 0 && std::abs(geometry::layer_of(q)) >= max_layers) continue;
        reps.push_back(q);
      }
  return reps;
}

}  // namespace mip

std::optional<std::vector<ModuleSpec>> symmetric_start(const MipOptions& o, const ModuleParams& params,
                                                       double seconds, unsigned long long seed, std::string* note) {
  auto say = [&](const std::string& m) {
    if (note) *note = m;
  };
  const int n = o.modules;
  if (n % mip::kOrbitSize != 0) {
    say("no symmetric start: n = " + std::to_string(n) + " is not a multiple of 6");
    return std::nullopt;
  }
  const std::vector<int>& allowed = o.constraints.allowed_rotors.empty() ? upward_rotors() : o.constraints.allowed_rotors;
  const auto orbits = mip::rotor_orbits(allowed);
  const auto reps = mip::site_orbit_representatives(mip::kOrbitBox, o.constraints.max_layers);
  if (orbits.empty() || static_cast<int>(reps.size()) < n / mip::kOrbitSize) {
    say("no symmetric start: no rotor or site orbit of the point group C3v fits the constraints");
    return std::nullopt;
  }
  // Only configurations inside the model's site set (for some root) are kept, so that the start
  // does not enlarge the model.
  const std::vector<LatticePoint> fit_sites = o.sites ? *o.sites : graph_sites(o.graph_radius >= 0 ? o.graph_radius : n / 2);
  // Random sampling (seeded) of orbit choices, each scored exactly; the best valid one is kept.
  Constraints k = o.constraints;
  k.hover = HoverMode::kUniform;
  std::mt19937_64 rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<std::vector<ModuleSpec>> best;
  double best_merit = -mip::kInf;
  long long tried = 0, valid = 0;
  std::vector<ModuleSpec> m;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds &&
         !o.cancel.requested() && (o.symmetric_samples <= 0 || tried < o.symmetric_samples)) {
    ++tried;
    if (!mip::sample(rng, n, reps, orbits, m) || (o.start_must_fit && !mip::start_fits(m, fit_sites))) continue;
    const Score sc = score(m, params, o.objective, k, o.score);
    if (!sc.feasible) continue;
    ++valid;
    if (sc.merit > best_merit) {
      best_merit = sc.merit;
      best = m;
    }
  }
  if (!best) {
    say("no symmetric start: none of " + std::to_string(tried) +
        " sampled C3v configurations is valid and inside the site set");
    return std::nullopt;
  }
  std::ostringstream msg;
  msg << "symmetric start: best of " << valid << " valid C3v configurations (" << tried << " sampled), value "
      << (is_maximised(o.objective) ? best_merit : -best_merit);
  say(msg.str());
  return best;
}

}  // namespace dodeca::optimize
