// The flight-stack exports read back as their consumers read them.
// - px4-params: the CA_ROTOR parameters turned into PX4's effectiveness matrix with PX4's own
//   formula (src/modules/control_allocator/VehicleActuatorEffectiveness/ActuatorEffectivenessRotors.cpp:
//   thrust = ct * axis, moment = ct * position.cross(axis) - ct * km * axis, FRD), which must be
//   M_tt (Fact II.6) to the 6 decimals the file prints.
// - ardupilot-lua: the script run by lua5.4 against ArduPilot's scripting names (MotorsMatrix:
//   add_motor_raw / set_throttle_factor / init, Motors_6DoF:add_motor / init, as
//   libraries/AP_Scripting/docs/docs.lua declares them; tests/io/ardupilot_stub.lua), which hands
//   back the factors it received: they are the allocation matrix's columns in FRD up to the
//   positive scale of each axis, so M_tt times the rebuilt matrix is the range projector.

#include <map>
#include <regex>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/io/exports.hpp"
#include "export_cases.hpp"

namespace dodeca::exports_test {
namespace {

std::map<std::string, double> px4_values(const std::string& text) {
  std::map<std::string, double> v;
  const std::regex line(R"(param set-default (CA_\w+) (\S+))");
  for (std::sregex_iterator it(text.begin(), text.end(), line), end; it != end; ++it) v[(*it)[1]] = std::stod((*it)[2]);
  return v;
}

TEST(Px4Params, Px4sEffectivenessIsTheActuationMatrix) {
  for (const Configuration& c : all_cases()) {
    SCOPED_TRACE(c.name());
    const auto P = px4_values(io::px4_params(c));
    ASSERT_EQ(static_cast<int>(P.at("CA_ROTOR_COUNT")), c.size());
    std::vector<Vector3> p, eta;
    std::vector<double> spin;
    ActuationMatrix M(6, c.size());
    for (int i = 0; i < c.size(); ++i) {
      const std::string r = "CA_ROTOR" + std::to_string(i) + "_";
      const Vector3 pos(P.at(r + "PX"), P.at(r + "PY"), P.at(r + "PZ"));
      const Vector3 axis(P.at(r + "AX"), P.at(r + "AY"), P.at(r + "AZ"));
      const double ct = P.at(r + "CT"), km = P.at(r + "KM");
      const Vector3 thrust = ct * axis, moment = ct * pos.cross(axis) - ct * km * axis;
      M.col(i) << io::body_to_frd(thrust), io::body_to_frd(moment);  // FRD → body is its own inverse
      p.push_back(io::body_to_frd(pos));
      eta.push_back(io::body_to_frd(axis));
      spin.push_back(km < 0 ? 1.0 : -1.0);  // PX4: KM > 0 for CCW
    }
    // Printed with 6 decimals: 5e-7 m and 5e-7 of a unit vector, times k_th and the lever arms.
    const ActuationMatrix M_ref = actuation_matrix(c);
    EXPECT_LT((M - M_ref).cwiseAbs().maxCoeff(), 1e-4);
    for (int i = 0; i < c.size(); ++i) {
      EXPECT_LT((p[static_cast<std::size_t>(i)] - c.position_m(i)).norm(), 1e-6) << "rotor " << i;
      EXPECT_LT((eta[static_cast<std::size_t>(i)] - c.rotor(i)).norm(), 2e-6) << "rotor " << i;
      EXPECT_EQ(spin[static_cast<std::size_t>(i)], c.spin(i)) << "rotor " << i;
    }
  }
}

/// Runs the frame under lua5.4 with the stub; the factors it received, one row per motor
/// (roll, pitch, yaw, throttle, forward, right).
Eigen::MatrixXd lua_factors(const std::string& script, int n) {
  const TempFile f("frame.lua", script);
  std::string out;
  const int st = run(std::string("DODECA_STUB_FACTORS=1 /usr/bin/lua5.4 ") + DODECA_SOURCE_DIR +
                         "/tests/io/ardupilot_stub.lua " + f.path(),
                     &out);
  EXPECT_EQ(st, 0) << out;
  Eigen::MatrixXd F = Eigen::MatrixXd::Constant(n, 6, std::nan(""));
  const std::regex line(R"(FACTORS (\d+) (\S+) (\S+) (\S+) (\S+) (\S+) (\S+))");
  for (std::sregex_iterator it(out.begin(), out.end(), line), end; it != end; ++it)
    for (int k = 0; k < 6; ++k) F(std::stoi((*it)[1]), k) = std::stod((*it)[k + 2]);
  EXPECT_TRUE(F.allFinite()) << out;
  return F;
}

TEST(ArduPilotLua, TheFactorsAreTheAllocationMatrixInFrd) {
  int checked = 0;
  for (const Configuration& c : all_cases()) {
    SCOPED_TRACE(c.name());
    const ActuationMatrix M = actuation_matrix(c);
    const int dof = degrees_of_freedom(M);
    const AllocationMatrix C = dynamics::pseudo_inverse(M);
    std::string script;
    try {
      script = io::ardupilot_lua(c, C, dof, "pinv");
    } catch (const InputError& e) {
      // MotorsMatrix cannot take a negative throttle factor; the export says so and writes nothing.
      EXPECT_LT(dof, 6);
      EXPECT_NE(std::string(e.what()).find("negative throttle factor"), std::string::npos) << e.what();
      continue;
    }
    const Eigen::MatrixXd F = lua_factors(script, c.size());
    if (::testing::Test::HasFailure()) return;
    // ArduPilot's axes: roll = τx, pitch = τy, yaw = τz (FRD), throttle = −f_z FRD = f_z of the
    // body frame (up), forward = f_x, right = f_y FRD. As columns of C in dodeca's t order:
    const int axis_of[6] = {kTx, kTy, kTz, kFz, kFx, kFy};
    const double frd_sign[6] = {1.0, -1.0, -1.0, 1.0, 1.0, -1.0};
    const int used = dof >= 6 ? 6 : 4;
    Eigen::MatrixXd C_rebuilt = Eigen::MatrixXd::Zero(c.size(), 6);
    for (int k = 0; k < used; ++k) {
      const VectorX ref = frd_sign[k] * C.col(axis_of[k]);
      const VectorX f = F.col(k);
      // f = ref / s for one positive s per axis, to the 6 decimals the script prints.
      if (ref.norm() < 1e-12) {
        EXPECT_LT(f.norm(), 1e-6) << "axis " << k;
        continue;
      }
      const double s = ref.norm() / std::max(f.norm(), 1e-300);
      EXPECT_LT((f * s - ref).cwiseAbs().maxCoeff(), 1e-6 * s * 2.0) << "axis " << k;
      EXPECT_GT(f.dot(ref), 0.0) << "axis " << k;
      C_rebuilt.col(axis_of[k]) = frd_sign[k] * s * f;
    }
    // M C is the projector on the range of M_tt on the axes the frame drives.
    const Eigen::MatrixXd H = dynamics::range_projector(M);
    for (int k = 0; k < used; ++k)
      EXPECT_LT((M * C_rebuilt.col(axis_of[k]) - H.col(axis_of[k])).norm(), 1e-4) << "axis " << k;
    ++checked;
  }
  EXPECT_GE(checked, static_cast<int>(builtin_list().size()) + 10);
}

}  // namespace
}  // namespace dodeca::exports_test
