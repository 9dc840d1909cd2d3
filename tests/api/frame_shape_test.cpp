// The frame-shape JSON of a structure report: joints in the vehicle's own centred body frame
// (each module's 20 vertex joints average to its centre) and the load case's translations.

#include <gtest/gtest.h>

#include "dodeca/api/frame_shape.hpp"
#include "dodeca/config/builtins.hpp"

namespace dodeca::api {
namespace {

TEST(ApiFrameShape, JointsSurroundTheModulesAndDisplacementsAreTheLoadCase) {
  const Configuration c = builtin("tetra-quad");
  StructureRequest q;
  q.load_case = "sigma1";
  q.relative = false;
  const StructureReport r = structure(c, q);
  const auto j = frame_shape_json(r);
  const auto& f = r.analysis->frame();
  ASSERT_EQ(j["joints_m"].size(), static_cast<std::size_t>(f.num_joints()));
  ASSERT_EQ(j["members"].size(), static_cast<std::size_t>(f.num_members()));
  for (int i = 0; i < c.size(); ++i) {
    Vector3 mean = Vector3::Zero();
    for (int g : f.module_joints[static_cast<std::size_t>(i)]) {
      const auto& p = j["joints_m"][static_cast<std::size_t>(g)];
      mean += Vector3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()) / 20.0;
    }
    EXPECT_LT((mean - c.position_m(i)).norm(), 1e-9) << "module " << i;
  }
  // σ1's worst unit force moves the joints by σ1 in norm (eq. 28).
  double sq = 0.0;
  for (const auto& d : j["displacement_m"])
    for (const auto& x : d) sq += x.get<double>() * x.get<double>();
  EXPECT_NEAR(std::sqrt(sq), r.result.sigma1, 1e-6 * r.result.sigma1);
  EXPECT_EQ(j["axial_load_n"].size(), static_cast<std::size_t>(f.num_members()));
  EXPECT_EQ(j["load_case"].get<std::string>(), "sigma1");
}

}  // namespace
}  // namespace dodeca::api
