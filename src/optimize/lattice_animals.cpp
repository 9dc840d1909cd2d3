#include "dodeca/optimize/lattice_animals.hpp"

#include <algorithm>
#include <string>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/lattice_symmetry.hpp"
#include "dodeca/status.hpp"

namespace dodeca::optimize {

std::vector<LatticePoint> canonical_translation(std::vector<LatticePoint> pts) {
  if (pts.empty()) return pts;
  std::sort(pts.begin(), pts.end());
  const LatticePoint o = pts.front();
  for (auto& p : pts) p = geometry::operator-(p, o);
  return pts;
}

std::vector<LatticePoint> canonical_rotation(const std::vector<LatticePoint>& pts) {
  std::vector<LatticePoint> best = canonical_translation(pts), cur(pts.size());
  for (const auto& g : geometry::vertical_symmetries()) {
    for (std::size_t i = 0; i < pts.size(); ++i) cur[i] = g.apply(pts[i]);
    best = std::min(best, canonical_translation(cur));
  }
  return best;
}

namespace {

/// Redelmeier's algorithm on the lattice, restricted to the points not less than the origin (in the
/// order of canonical_translation), so that every animal is generated once, as the one whose least
/// point is the origin. A point is "seen" from the moment it joins the untried set of some level
/// until that level returns; a point seen is never added again below it, which is what makes every
/// animal appear exactly once.
class Redelmeier {
 public:
  Redelmeier(int n, bool modulo_rotation, const std::function<bool(const std::vector<LatticePoint>&)>& visit)
      : n_(n), side_(2 * n + 1), modulo_rotation_(modulo_rotation), visit_(visit),
        seen_(static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_), 0) {}

  long long run() {
    const LatticePoint origin{0, 0, 0};
    seen_[index(origin)] = 1;
    grow({origin});
    return visited_;
  }

 private:
  /// Coordinates stay within ±(n − 1) of the origin: each step moves every coordinate by ≤ 1.
  [[nodiscard]] std::size_t index(const LatticePoint& p) const {
    const auto s = static_cast<std::size_t>(side_);
    return (static_cast<std::size_t>(p[0] + n_) * s + static_cast<std::size_t>(p[1] + n_)) * s +
           static_cast<std::size_t>(p[2] + n_);
  }

  /// Takes each untried point in turn into the animal; a point taken and given back stays seen, so
  /// the animals grown afterwards at this level are those without it.
  void grow(std::vector<LatticePoint> untried) {
    while (!untried.empty() && !stopped_) {
      const LatticePoint c = untried.back();
      untried.pop_back();
      animal_.push_back(c);
      if (static_cast<int>(animal_.size()) == n_) {
        emit();
      } else {
        std::vector<LatticePoint> next = untried;
        const std::size_t first_new = next.size();
        for (const auto& d : geometry::neighbour_offsets()) {
          const LatticePoint q = geometry::operator+(c, d);
          if (q < LatticePoint{0, 0, 0} || seen_[index(q)]) continue;
          seen_[index(q)] = 1;
          next.push_back(q);
        }
        const std::vector<LatticePoint> added(next.begin() + static_cast<std::ptrdiff_t>(first_new), next.end());
        grow(std::move(next));
        for (const auto& q : added) seen_[index(q)] = 0;
      }
      animal_.pop_back();
    }
  }

  void emit() {
    std::vector<LatticePoint> a = animal_;
    std::sort(a.begin(), a.end());  // the least point is the origin: this is the canonical form
    if (modulo_rotation_ && canonical_rotation(a) != a) return;  // not its orbit's least member
    ++visited_;
    if (!visit_(a)) stopped_ = true;
  }

  int n_, side_;
  bool modulo_rotation_;
  const std::function<bool(const std::vector<LatticePoint>&)>& visit_;
  std::vector<unsigned char> seen_;
  std::vector<LatticePoint> animal_;
  long long visited_ = 0;
  bool stopped_ = false;
};

}  // namespace

long long for_each_lattice_animal(int n, bool modulo_rotation,
                                  const std::function<bool(const std::vector<LatticePoint>&)>& visit) {
  if (n < 1) throw InputError("lattice animals: n must be >= 1, got " + std::to_string(n));
  return Redelmeier(n, modulo_rotation, visit).run();
}

std::vector<std::vector<LatticePoint>> lattice_animals(int n, bool modulo_rotation) {
  if (n < 1 || n > kMaxListedAnimalSize)
    throw InputError("lattice_animals: n must be in 1.." + std::to_string(kMaxListedAnimalSize) + ", got " +
                     std::to_string(n));
  std::vector<std::vector<LatticePoint>> all;
  for_each_lattice_animal(n, modulo_rotation, [&](const std::vector<LatticePoint>& a) {
    all.push_back(a);
    return true;
  });
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace dodeca::optimize
