// The moves of the annealing search.
#include "moves.hpp"

#include <algorithm>

#include "dodeca/geometry/lattice.hpp"

namespace dodeca::optimize::annealing {

bool connected_without(const std::vector<ModuleSpec>& m, std::size_t skip) {
  return is_connected(m, static_cast<int>(skip));
}

namespace {
/// The lattice points of the modules not in `skip`, sorted (for binary_search).
std::vector<LatticePoint> sorted_points(const std::vector<ModuleSpec>& m, const std::vector<char>& skip) {
  std::vector<LatticePoint> pts;
  pts.reserve(m.size());
  for (std::size_t k = 0; k < m.size(); ++k)
    if (!skip[k]) pts.push_back(m[k].lattice);
  std::sort(pts.begin(), pts.end());
  return pts;
}
}  // namespace

std::vector<LatticePoint> relocation_sites(const std::vector<ModuleSpec>& m, std::size_t skip) {
  // Sorted vectors rather than std::set (the same sites in the same order): a third of the
  // search's moves ask for these, and the tree's node allocations were 5 % of its time.
  std::vector<char> without(m.size(), 0);
  without[skip] = 1;
  const std::vector<LatticePoint> occ = sorted_points(m, without);
  std::vector<LatticePoint> sites;
  sites.reserve(occ.size() * geometry::neighbour_offsets().size());
  for (const auto& q : occ)
    for (const auto& d : geometry::neighbour_offsets()) sites.push_back(geometry::operator+(q, d));
  std::sort(sites.begin(), sites.end());
  sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
  const LatticePoint own = m[skip].lattice;
  std::erase_if(sites, [&](const LatticePoint& s) { return s == own || std::binary_search(occ.begin(), occ.end(), s); });
  return sites;
}

std::vector<char> branch_of(const std::vector<ModuleSpec>& c, std::size_t i, std::size_t j) {
  const std::size_t n = c.size();
  std::vector<char> moved(n, 0);
  std::vector<std::size_t> stack{i};
  moved[i] = 1;
  std::size_t count = 1;
  while (!stack.empty()) {
    const std::size_t a = stack.back();
    stack.pop_back();
    for (std::size_t k = 0; k < n; ++k)
      if (!moved[k] && k != j && geometry::are_neighbours(c[a].lattice, c[k].lattice)) {
        moved[k] = 1;
        ++count;
        stack.push_back(k);
      }
  }
  if (2 * count > n)  // the complement is the same change up to a translation of the whole
    for (auto& f : moved) f = !f;
  return moved;
}

bool shift(std::vector<ModuleSpec>& c, const std::vector<char>& moved, const LatticePoint& d) {
  const std::vector<LatticePoint> rest = sorted_points(c, moved);  // the modules that stay
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!moved[k]) continue;
    c[k].lattice = geometry::operator+(c[k].lattice, d);
    if (std::binary_search(rest.begin(), rest.end(), c[k].lattice)) return false;
  }
  return is_connected(c);
}

std::vector<std::size_t> neighbours_of(const std::vector<ModuleSpec>& c, std::size_t i) {
  std::vector<std::size_t> nb;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (k != i && geometry::are_neighbours(c[i].lattice, c[k].lattice)) nb.push_back(k);
  return nb;
}

bool shift_branch(std::vector<ModuleSpec>& c, Rng& rng) {
  const std::size_t i = rng.below(c.size());
  const std::vector<std::size_t> nb = neighbours_of(c, i);
  if (nb.empty()) return false;
  const std::size_t j = nb[rng.below(nb.size())];
  const auto& offsets = geometry::neighbour_offsets();
  return shift(c, branch_of(c, i, j), offsets[rng.below(offsets.size())]);
}

std::optional<Move> propose(const std::vector<ModuleSpec>& cur, const std::vector<int>& allowed, Rng& rng) {
  Move mv{cur, -1, {}};
  std::vector<ModuleSpec>& c = mv.candidate;
  const std::size_t n = c.size();
  // 3/9 relocate (+refit), 3/9 rotor, 1/9 spin, 1/9 swap, 1/9 branch shift.
  const std::size_t kind = rng.below(9);
  if (kind == 8) {
    if (n < 3 || !shift_branch(c, rng)) return std::nullopt;
    return mv;
  }
  if (kind < 3 && n > 1) {
    const std::size_t i = rng.below(n);
    if (!connected_without(c, i)) return std::nullopt;
    const std::vector<LatticePoint> frontier = relocation_sites(c, i);
    if (frontier.empty()) return std::nullopt;
    c[i].lattice = frontier[rng.below(frontier.size())];
    // A module moved with its old rotor rarely fits its new site (wake, arm): refit it.
    mv.refit = static_cast<int>(i);
    return mv;
  }
  if (kind < 6) {
    const std::size_t i = rng.below(n);
    const int r = allowed[rng.below(allowed.size())];
    if (r == c[i].rotor) return std::nullopt;
    c[i].rotor = r;
    mv.known = {true, {static_cast<int>(i), -1}};
    return mv;
  }
  if (kind == 6) {
    const std::size_t i = rng.below(n);
    c[i].spin = c[i].spin == Spin::kCW ? Spin::kCCW : Spin::kCW;
    mv.known = {true, {-1, -1}};
    return mv;
  }
  if (n < 2) return std::nullopt;
  const std::size_t i = rng.below(n), j = rng.below(n);
  if (i == j || (c[i].rotor == c[j].rotor && c[i].spin == c[j].spin)) return std::nullopt;
  std::swap(c[i].rotor, c[j].rotor);
  std::swap(c[i].spin, c[j].spin);
  mv.known = {true, {static_cast<int>(i), static_cast<int>(j)}};
  return mv;
}

std::vector<ModuleSpec> normalised(std::vector<ModuleSpec> m) {
  if (m.empty()) return m;
  const LatticePoint o = m.front().lattice;
  for (auto& s : m) s.lattice = geometry::operator-(s.lattice, o);
  return m;
}

}  // namespace dodeca::optimize::annealing
