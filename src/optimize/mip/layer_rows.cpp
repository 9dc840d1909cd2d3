// The layer-count constraint (Constraints::max_layers) as binaries per layer.
#include "dodeca/geometry/lattice.hpp"
#include "rows.hpp"

namespace dodeca::optimize::mip {

std::map<int, int> add_layer_rows(const Layout& L, const ModelData& d, int max_layers, LinearModel& lp) {
  std::map<int, int> layer_col;  // layer -> column of its binary ℓ_j
  for (const auto& site : d.sites) {
    const int l = geometry::layer_of(site);
    if (!layer_col.count(l)) layer_col[l] = lp.add_column(0, 1);
  }
  for (int s = 0; s < L.N; ++s)
    lp.add_row({{L.chi(s), 1.0}, {layer_col[geometry::layer_of(d.sites[static_cast<std::size_t>(s)])], -1.0}}, -kInf, 0.0);
  Terms t;
  for (const auto& [l, col] : layer_col) t.push_back({col, 1.0});
  lp.add_row(t, -kInf, max_layers);
  return layer_col;
}

}  // namespace dodeca::optimize::mip
