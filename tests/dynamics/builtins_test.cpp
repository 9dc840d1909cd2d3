// The built-in library (docs/configuration.md, built-ins) checked against its description.

#include <gtest/gtest.h>

#include <cstdlib>

#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/lattice.hpp"

namespace dodeca {
namespace {

struct BuiltinExpectation {
  const char* name;
  int modules, layers, dof;
};

class Builtins : public ::testing::TestWithParam<BuiltinExpectation> {};

TEST_P(Builtins, MatchDescription) {
  const auto& e = GetParam();
  const Configuration c = builtin(e.name);
  EXPECT_EQ(c.size(), e.modules);
  EXPECT_EQ(c.num_layers(), e.layers);
  EXPECT_EQ(degrees_of_freedom(actuation_matrix(c)), e.dof);
  EXPECT_TRUE(hover_feasibility(c).feasible);
  // Balanced spins (equal CW and CCW, or as close as n allows) where yaw comes from drag alone:
  // the under-actuated built-ins. A 6DOF vehicle balances drag through its allocation, and the
  // optimised omni-12 (Program V.1) chose 4 CW / 8 CCW.
  int sum = 0;
  for (int i = 0; i < c.size(); ++i) sum += static_cast<int>(c.spin(i));
  if (e.dof < 6) {
    EXPECT_LE(std::abs(sum), c.size() % 2);
  }
  // Yaw controllable: the yaw torque axis lies in range(M_tt).
  const ActuationMatrix M = actuation_matrix(c);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Myaw(6, M.cols() + 1);
  Myaw << M, Wrench::Unit(kTz);
  EXPECT_EQ(degrees_of_freedom(Myaw), degrees_of_freedom(M)) << "yaw not controllable";
  // Rotors give positive vertical thrust.
  for (int i = 0; i < c.size(); ++i) EXPECT_GT(c.rotor(i).z(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(DesignTable, Builtins,
                         ::testing::Values(BuiltinExpectation{"quadrotor", 4, 1, 4},
                                           BuiltinExpectation{"hexarotor", 6, 1, 4},
                                           BuiltinExpectation{"hexarotor-6dof", 6, 1, 6},
                                           BuiltinExpectation{"tetra-quad", 4, 2, 4},
                                           BuiltinExpectation{"tetra-deca", 10, 3, 4},
                                           BuiltinExpectation{"tetra-hexadeca", 16, 4, 4},
                                           BuiltinExpectation{"array-4x4", 16, 1, 4},
                                           BuiltinExpectation{"omni-12", 12, 2, 6},
                                           BuiltinExpectation{"omni-6", 6, 2, 6}),
                         [](const auto& info) {
                           std::string s = info.param.name;
                           for (auto& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

TEST(Builtins, TetraShapesArePairwiseConnected) {
  // A tetra-quad is a tetrahedron: every pair of modules is connected (Section II.B).
  const Configuration c = builtin("tetra-quad");
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_TRUE(geometry::are_neighbours(c.modules()[i].lattice, c.modules()[j].lattice));
}

}  // namespace
}  // namespace dodeca
