// Uses the installed dodeca package: builds a tilted 6DOF vehicle in code and prints its degrees of
// freedom, hover feasibility and maximum compliance sigma1 (eq. 28). check_consumer.py compares
// the output with the dodeca tool's JSON for the same vehicle written as a file.

#include <array>
#include <cstdio>
#include <exception>
#include <vector>

#include "dodeca/config/configuration.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"  // SolveStatus
#include "dodeca/structure/indicators.hpp"

namespace {

/// One module: lattice site, rotor direction by tilt and azimuth (degrees), spin.
struct Site {
  dodeca::LatticePoint lattice;
  double tilt_deg;
  double azimuth_deg;
  dodeca::Spin spin;
};

/// A 2 x 3 rhombus in one layer, rotors tilted by 41.81 and 70.53 degrees (directions of H).
dodeca::Configuration tilted_rhombus() {
  using dodeca::Spin;
  const std::array<Site, 6> sites{{{{0, 0, 0}, 41.81, 247.76, Spin::kCW},
                                   {{1, -1, 0}, 70.53, 330.0, Spin::kCCW},
                                   {{2, -2, 0}, 70.53, 210.0, Spin::kCW},
                                   {{1, 0, -1}, 70.53, 90.0, Spin::kCCW},
                                   {{2, -1, -1}, 41.81, 7.76, Spin::kCW},
                                   {{3, -2, -1}, 41.81, 127.76, Spin::kCCW}}};
  std::vector<dodeca::ModuleSpec> modules;
  for (const Site& s : sites) {
    const dodeca::Vector3 eta = dodeca::geometry::direction_from_tilt_azimuth(s.tilt_deg, s.azimuth_deg);
    modules.push_back({s.lattice, dodeca::geometry::nearest_direction(eta), s.spin});
  }
  return dodeca::Configuration::create("tilted-rhombus", modules, dodeca::ModuleParams{});
}

}  // namespace

int main() {
  try {
    const dodeca::Configuration c = tilted_rhombus();
    const dodeca::VehicleSummary s = dodeca::summarize(c);
    const dodeca::structure::StructureResult r = dodeca::structure::analyze_structure(c);
    if (r.status != dodeca::SolveStatus::kOptimal) {
      std::fprintf(stderr, "dodeca_consumer: structure: %s\n", r.message.c_str());
      return 1;
    }
    std::printf("configuration %s: %d modules\n", c.name().c_str(), c.size());
    std::printf("dof %d\n", s.dof);
    std::printf("hover_feasible %s\n", s.hover.feasible ? "true" : "false");
    std::printf("thrust_to_weight %.17g\n", s.hover.thrust_to_weight);
    std::printf("sigma1 %.17g m/N\n", r.sigma1);
    return 0;
  } catch (const std::exception& e) {  // dodeca::InputError for bad input, with the field at fault
    std::fprintf(stderr, "dodeca_consumer: %s\n", e.what());
    return 1;
  }
}
