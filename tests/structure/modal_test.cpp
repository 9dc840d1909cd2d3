// Modal analysis: free-free beam closed form, rigid modes discarded, mass bookkeeping.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dodeca/config/builtins.hpp"
#include "dodeca/structure/modal.hpp"

namespace dodeca::structure {
namespace {

TEST(Modal, FreeFreeBeamFirstBendingFrequency) {
  // 20 collinear elements, 1 m: f1 = (β1 L)² / (2π L²) √(EI/ρA), β1 L = 4.7300407 (free-free).
  // Cubic elements with consistent mass converge as h⁴: 20 elements give < 1e-4 relative error;
  // 1e-3 leaves margin.
  constexpr int kElements = 20;
  Frame f;
  for (int i = 0; i <= kElements; ++i) f.joints.emplace_back(static_cast<double>(i) / kElements, 0.0, 0.0);
  for (int i = 0; i < kElements; ++i) f.members.push_back({i, i + 1});
  const BeamSection s = tube_section(TubeParams{});
  FrameAnalysis fa(f, s);
  ModalOptions o;
  o.num_modes = 3;
  const ModalResult r = modal_analysis_frame(fa, VectorX(), o);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  const double bl = 4.7300407448627;
  const double f1 = bl * bl / (2 * std::numbers::pi) * std::sqrt(s.youngs_modulus_pa * s.moment_y_m4 / (s.density_kg_m3 * s.area_m2));
  ASSERT_GE(r.frequencies_hz.size(), 2);
  EXPECT_NEAR(r.frequencies_hz[0], f1, 1e-3 * f1);  // bending in y and z: a double eigenvalue
  EXPECT_NEAR(r.frequencies_hz[1], f1, 1e-3 * f1);
  EXPECT_NEAR(r.total_mass_kg, s.density_kg_m3 * s.area_m2 * 1.0, 1e-12);
}

TEST(Modal, QuadrotorModesAreElasticAndMassIsTheVehicleMass) {
  const Configuration c = builtin("quadrotor");
  auto fa = make_frame_analysis(c);
  const ModalResult r = modal_analysis(c, *fa);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  ASSERT_EQ(r.frequencies_hz.size(), 6);
  EXPECT_GT(r.frequencies_hz[0], 1.0);  // no rigid mode left
  for (int k = 1; k < 6; ++k) EXPECT_GE(r.frequencies_hz[k], r.frequencies_hz[k - 1]);
  EXPECT_NEAR(r.total_mass_kg, 4 * c.params().mass_kg, 1e-9);
  EXPECT_NEAR(r.hover_rotor_hz, 138.0 * std::sqrt(0.3), 2.0);  // u_h ≈ 0.30 (Table II)
}

}  // namespace
}  // namespace dodeca::structure
