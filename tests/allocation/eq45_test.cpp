// Eq. (45): the tetra-quad's unique allocation matrix, column by column up to column scales.
#include <gtest/gtest.h>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/allocation/problem.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"

namespace dodeca::allocation {
namespace {

TEST(Eq45, TetraQuadUniqueAllocationMatchesThePaper) {
  // Rows: modules in built-in order (top, then the three bottom ones); columns f_z, τ_x, τ_y, τ_z.
  Eigen::Matrix4d paper;
  paper << 1, -1, 3, 3,  //
      1, -1, -1, -1,     //
      1, 1, -3, -1,      //
      1, 1, 1, -1;
  const Configuration c = builtin("tetra-quad");
  const ActuationMatrix M = actuation_matrix(c);
  ASSERT_EQ(degrees_of_freedom(M), 4);
  const AllocationMatrix C = dynamics::pseudo_inverse(M);  // unique: n = rank (Section III.B)
  EXPECT_TRUE(dynamics::check_proper(M, C).ok(1e-12));
  // f_x, f_y are outside range(M_tt): a proper C maps them to 0 (Definition III.5).
  EXPECT_LT(C.leftCols(2).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff());
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd col = C.col(2 + k);
    const Eigen::VectorXd ref = paper.col(k);
    const double scale = col.dot(ref) / ref.squaredNorm();
    EXPECT_GT(std::abs(scale), 0.0);
    EXPECT_LT((col - scale * ref).norm(), 1e-9 * col.norm()) << "column " << k << ":\n" << col.transpose();
  }
}

}  // namespace
}  // namespace dodeca::allocation
