#include "dodeca/optimize/enumerate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/lattice_symmetry.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::optimize {

std::string EnumerationOptions::validate() const {
  if (modules < 1 || modules > kMaxListedAnimalSize)
    return "modules: expected 1.." + std::to_string(kMaxListedAnimalSize) + ", got " + std::to_string(modules);
  if (positions && static_cast<int>(positions->size()) != modules) return "positions: must list `modules` points";
  if (max_candidates < 1) return "max_candidates: must be >= 1";
  if (std::string w = constraints.validate(); !w.empty()) return w;
  return score.validate();
}

bool rotation_reduction_exact(const Constraints& c, const std::vector<int>& allowed) {
  const std::set<int> set(allowed.begin(), allowed.end());
  for (const auto& g : geometry::vertical_symmetries())
    for (int r : allowed)
      if (!set.count(g.rotor[static_cast<std::size_t>(r)])) return false;
  using allocation::Subspace;
  for (const auto& m : c.min_authority)
    if (m.axis == Subspace::kFx || m.axis == Subspace::kFy || m.axis == Subspace::kTx || m.axis == Subspace::kTy)
      return false;
  return true;
}

EnumerationResult enumerate(const EnumerationOptions& o, const ModuleParams& params) {
  if (std::string why = o.validate(); !why.empty()) throw InputError(why);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> allowed = o.constraints.allowed_rotors.empty() ? upward_rotors() : o.constraints.allowed_rotors;
  std::vector<std::vector<LatticePoint>> animals;
  EnumerationResult res;
  if (o.positions) {
    animals.push_back(*o.positions);
  } else {
    res.rotation_reduced = o.reduce_rotation && rotation_reduction_exact(o.constraints, allowed);
    animals = lattice_animals(o.modules, res.rotation_reduced);
  }
  const int n = o.modules;
  const double per = std::pow(static_cast<double>(allowed.size()), n) * std::pow(2.0, n - (o.fix_first_spin ? 1 : 0));
  if (per * static_cast<double>(animals.size()) > static_cast<double>(o.max_candidates))
    throw InputError("enumerate: " + std::to_string(static_cast<long long>(per * static_cast<double>(animals.size()))) +
                     " candidates exceed max_candidates = " + std::to_string(o.max_candidates));
  res.animals = static_cast<long long>(animals.size());
  Constraints no_wake = o.constraints;
  no_wake.wake = false;  // checked once per (positions, rotors) below
  const unsigned spin_count = 1u << n;
  std::vector<ModuleSpec> m(static_cast<std::size_t>(n));
  for (const auto& a : animals) {
    for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)].lattice = a[static_cast<std::size_t>(i)];
    std::vector<std::size_t> digit(static_cast<std::size_t>(n), 0);
    while (true) {
      for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)].rotor = allowed[digit[static_cast<std::size_t>(i)]];
      const bool wake_ok = !o.constraints.wake || !first_wake_violation(m, params, o.constraints.wake_disc_radius_m);
      for (unsigned s = 0; s < spin_count; ++s) {
        if (o.fix_first_spin && (s & 1u)) continue;
        ++res.candidates;
        if (!wake_ok) continue;
        for (int i = 0; i < n; ++i) m[static_cast<std::size_t>(i)].spin = (s >> i) & 1u ? Spin::kCCW : Spin::kCW;
        const Score sc = score(m, params, o.objective, no_wake, o.score);
        if (!sc.feasible) continue;
        ++res.feasible;
        if (!res.found || sc.merit > res.score.merit) {
          res.found = true;
          res.best = m;
          res.score = sc;
        }
      }
      int k = 0;
      while (k < n && ++digit[static_cast<std::size_t>(k)] == allowed.size()) digit[static_cast<std::size_t>(k++)] = 0;
      if (k == n) break;
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace dodeca::optimize
