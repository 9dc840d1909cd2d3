// Builds a vehicle by adding modules one at a time and prints its model after each addition:
// modules, degrees of freedom (rank of M_tt, Definition III.1), mass (eq. 3), hover feasibility
// (Definition III.3) and the singular values of M_tt.
//
// The six modules form a ring around an empty lattice site, rotors alternately tilted by 70.53 and
// 41.81 degrees: each addition is a neighbour of the previous module, so every intermediate vehicle
// is valid, and the DOF grows by one per module up to 6.

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "example_main.hpp"

namespace {

/// "[i,j,k]" without spaces (one column of the table).
std::string lattice_text(const dodeca::LatticePoint& q) {
  char text[48];
  std::snprintf(text, sizeof text, "[%d,%d,%d]", q[0], q[1], q[2]);
  return text;
}

/// Prints one row of the table: the module just added and the model of the vehicle so far.
void print_row(const dodeca::Configuration& c, const dodeca::VehicleSummary& s) {
  const dodeca::ModuleSpec& m = c.modules().back();
  const auto& d = dodeca::geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)];
  const char* spin = m.spin == dodeca::Spin::kCW ? "cw" : "ccw";
  std::printf("%-2d %-11s #%-2d %6.2f %7.2f  %-4s %-3d %-7.3f %-5s %-6.3f", c.size(), lattice_text(m.lattice).c_str(),
              m.rotor, d.tilt_deg, d.azimuth_deg, spin, s.dof, s.mass_kg, s.hover.feasible ? "yes" : "no",
              s.hover.thrust_to_weight);
  for (Eigen::Index i = 0; i < s.singular_values.size(); ++i) std::printf(" %.6g", s.singular_values(i));
  std::printf("\n");
}

}  // namespace

int main() {
  using dodeca::Spin;
  // Ring around the empty site (0, 0, 0), neighbour after neighbour; rotor indices of H.
  const std::array<dodeca::ModuleSpec, 6> ring{{{{-1, 0, 1}, 1, Spin::kCW},
                                                {{0, -1, 1}, 10, Spin::kCCW},
                                                {{1, -1, 0}, 4, Spin::kCW},
                                                {{1, 0, -1}, 9, Spin::kCCW},
                                                {{0, 1, -1}, 2, Spin::kCW},
                                                {{-1, 1, 0}, 8, Spin::kCCW}}};
  return run_example([&] {
    std::printf("n  lattice     rotor  tilt azimuth spin dof mass_kg hover t/w    singular values of M_tt\n");
    std::vector<dodeca::ModuleSpec> modules;
    for (const dodeca::ModuleSpec& m : ring) {
      modules.push_back(m);
      const auto c = dodeca::Configuration::create("ring", modules, dodeca::ModuleParams{});
      print_row(c, dodeca::summarize(c));
    }
  });
}
