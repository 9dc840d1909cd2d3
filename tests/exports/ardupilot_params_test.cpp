// `export --format ardupilot-params`: every key is one ArduPilot defines, and the gains, read back
// through the scripting frame's factors (the `ardupilot-lua` export), give the rate loop the poles
// dodeca's tuning placed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "dodeca/api/export.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/ardupilot_params.hpp"
#include "dodeca/io/mjcf.hpp"
#include "dodeca/sim/allocator.hpp"
#include "dodeca/sim/controller.hpp"

namespace dodeca {
namespace {

/// The keys the file may hold, each with the ArduPilot source (ArduPilot/ardupilot) that defines it.
/// Group prefixes: "MOT_" and "ATC_" are the motors and attitude-control groups of
/// ArduCopter/Parameters.cpp, "SCR_" AP_Scripting's, "SERVOn_" SRV_Channels'.
const std::map<std::string, std::string>& ardupilot_keys() {
  static const std::map<std::string, std::string> kKeys = [] {
    std::map<std::string, std::string> k{
        {"FRAME_CLASS", "ArduCopter/Parameters.cpp (values: libraries/AP_Motors/AP_Motors_Class.h, 15 "
                        "MOTOR_FRAME_SCRIPTING_MATRIX, 16 MOTOR_FRAME_6DOF_SCRIPTING)"},
        {"SCR_ENABLE", "libraries/AP_Scripting/AP_Scripting.cpp"},
        {"SERVO_32_ENABLE", "libraries/SRV_Channel/SRV_Channels.cpp"},
        {"MOT_PWM_MIN", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
        {"MOT_PWM_MAX", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
        {"MOT_THST_EXPO", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
        {"MOT_SPIN_ARM", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
        {"MOT_SPIN_MIN", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
        {"MOT_SPIN_MAX", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
        {"MOT_THST_HOVER", "libraries/AP_Motors/AP_MotorsMulticopter.cpp"},
    };
    for (const char* axis : {"RLL", "PIT", "YAW"}) {
      // RAT_RLL_ etc. are AC_PID subgroups (P, I, D, FF, IMAX: libraries/AC_PID/AC_PID.cpp).
      for (const char* term : {"P", "I", "D", "FF", "IMAX"})
        k[std::string("ATC_RAT_") + axis + "_" + term] = "libraries/AC_AttitudeControl/AC_AttitudeControl_Multi.cpp";
      // ANG_RLL_ etc. are AC_P subgroups (P: libraries/AC_PID/AC_P.cpp).
      k[std::string("ATC_ANG_") + axis + "_P"] = "libraries/AC_AttitudeControl/AC_AttitudeControl.cpp";
    }
    for (const char* a : {"R", "P", "Y"})
      k[std::string("ATC_ACCEL_") + a + "_MAX"] = "libraries/AC_AttitudeControl/AC_AttitudeControl.cpp";
    for (int n = 1; n <= 32; ++n)
      k["SERVO" + std::to_string(n) + "_FUNCTION"] = "libraries/SRV_Channel/SRV_Channel.cpp, SRV_Channels.cpp";
    return k;
  }();
  return kKeys;
}

std::map<std::string, double> parse_params(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream l(line);
    std::string key, rest;
    double value = NAN;
    l >> key >> value;
    EXPECT_TRUE(l && std::isfinite(value)) << "not 'NAME VALUE': " << line;
    EXPECT_FALSE(l >> rest) << "trailing text: " << line;
    EXPECT_EQ(out.count(key), 0u) << "duplicate " << key;
    out[key] = value;
  }
  return out;
}

/// Roll, pitch and yaw factors per motor, read from the Lua scripting frame.
std::array<VectorX, 3> lua_rpy_factors(const std::string& lua, int n) {
  std::array<VectorX, 3> f{VectorX::Zero(n), VectorX::Zero(n), VectorX::Zero(n)};
  const std::regex call(R"((?:add_motor_raw|add_motor)\((\d+), (-?[0-9.]+), (-?[0-9.]+), (-?[0-9.]+))");
  int seen = 0;
  for (auto it = std::sregex_iterator(lua.begin(), lua.end(), call); it != std::sregex_iterator(); ++it, ++seen) {
    const int i = std::stoi((*it)[1]);
    for (int a = 0; a < 3; ++a) f[static_cast<std::size_t>(a)](i) = std::stod((*it)[a + 2]);
  }
  EXPECT_EQ(seen, n);
  return f;
}

TEST(ArdupilotParams, EveryKeyIsOneArduPilotDefinesWithAValueInItsRange) {
  for (const BuiltinInfo& b : builtin_list()) {
    const Configuration c = builtin(b.name);
    const std::map<std::string, double> p = parse_params(api::export_config(c, {"ardupilot-params"}).text);
    for (const auto& [key, value] : p) EXPECT_EQ(ardupilot_keys().count(key), 1u) << b.name << ": " << key;
    const int dof = degrees_of_freedom(actuation_matrix(c));
    EXPECT_EQ(p.at("FRAME_CLASS"), dof >= 6 ? 16 : 15) << b.name;
    EXPECT_EQ(p.at("SCR_ENABLE"), 1);
    for (int i = 1; i <= c.size(); ++i) {
      // SRV_Channel.h: k_motor1..8 = 33..40, k_motor9..12 = 82..85, k_motor13.. = 160..
      const double f = p.at("SERVO" + std::to_string(i) + "_FUNCTION");
      EXPECT_EQ(f, i <= 8 ? 32 + i : i <= 12 ? 73 + i : 147 + i) << b.name << " motor " << i;
    }
    EXPECT_EQ(p.count("SERVO" + std::to_string(c.size() + 1) + "_FUNCTION"), 0u);
    EXPECT_LT(p.at("MOT_PWM_MIN"), p.at("MOT_PWM_MAX"));
    EXPECT_EQ(p.at("MOT_THST_EXPO"), 0.0);  // linear: thrust is proportional to u, u to the PWM
    EXPECT_LE(p.at("MOT_SPIN_ARM"), p.at("MOT_SPIN_MIN"));  // AP_MotorsMulticopter's arming check
    // MOT_THST_HOVER's @Range 0.2 .. 0.8.
    EXPECT_GE(p.at("MOT_THST_HOVER"), 0.2) << b.name;
    EXPECT_LE(p.at("MOT_THST_HOVER"), 0.8) << b.name;
    for (const char* axis : {"RLL", "PIT", "YAW"}) {
      const std::string r = std::string("ATC_RAT_") + axis + "_";
      EXPECT_GT(p.at(r + "P"), 0.0) << b.name;
      EXPECT_GE(p.at(r + "IMAX"), 0.0);
      EXPECT_LE(p.at(r + "IMAX"), 1.0);  // @Range 0 1
    }
    for (const char* a : {"R", "P", "Y"}) EXPECT_LE(p.at(std::string("ATC_ACCEL_") + a + "_MAX"), 180000.0);
  }
}

TEST(ArdupilotParams, MotorFunctionsFollowSrvChannel) {
  EXPECT_EQ(io::ardupilot_motor_function(1), 33);
  EXPECT_EQ(io::ardupilot_motor_function(8), 40);
  EXPECT_EQ(io::ardupilot_motor_function(9), 82);
  EXPECT_EQ(io::ardupilot_motor_function(12), 85);
  EXPECT_EQ(io::ardupilot_motor_function(13), 160);
  EXPECT_EQ(io::ardupilot_motor_function(32), 179);
  EXPECT_THROW((void)io::ardupilot_motor_function(33), InputError);
}

/// The hover throttle reproduces the hover input through the throttle factors: t f_thr ≈ u^h.
TEST(ArdupilotParams, HoverThrottleGivesTheHoverInput) {
  for (const char* name : {"quadrotor", "hexarotor", "tetra-deca"}) {
    const Configuration c = builtin(name);
    const std::map<std::string, double> p = parse_params(api::export_config(c, {"ardupilot-params"}).text);
    const VectorX u_h = io::export_hover_input(c);
    const io::ArdupilotFactors f = io::ardupilot_factors(c, dynamics::pseudo_inverse(actuation_matrix(c)), 4);
    const VectorX u = c.params().u_min + (c.params().u_max - c.params().u_min) * p.at("MOT_THST_HOVER") * f.throttle.array();
    EXPECT_LT((u - u_h).cwiseAbs().maxCoeff(), 1e-5) << name;
  }
}

/// Through ArduPilot's chain (output o → Δu = (u_max − u_min) o f → torque M_tt Δu), P and I give
/// the torque J (k_rate e + ki_rate ∫e) whose rate loop s³ + s²/τ + (k_rate/τ) s + ki_rate/τ has
/// the poles (s + ω)²(s + 1/τ − 2ω) at the bandwidth ω dodeca's tuning chose.
TEST(ArdupilotParams, GainsReproduceTheRateBandwidthThroughTheFactors) {
  const double tau = sim::kDefaultMotorTimeConstant;
  for (const BuiltinInfo& b : builtin_list()) {
    const Configuration c = builtin(b.name);
    const int n = c.size();
    const int dof = degrees_of_freedom(actuation_matrix(c));
    const std::map<std::string, double> p = parse_params(api::export_config(c, {"ardupilot-params"}).text);
    const std::array<VectorX, 3> f = lua_rpy_factors(api::export_config(c, {"ardupilot-lua"}).text, n);
    // dodeca's own tuning, recomputed here: the pinv allocation around the exports' hover input.
    const sim::PlantModel plant = sim::plant_from_configuration(c);
    Wrench t_h = Wrench::Zero();
    t_h(kFz) = plant.mass_kg * kGravity;
    const sim::MatrixAllocator alloc(dynamics::pseudo_inverse(plant.M_tt), io::export_hover_input(c), t_h, plant.u_min,
                                     plant.u_max);
    const sim::ControllerGains g = sim::tune_gains(
        plant, alloc, dof >= 6 ? sim::ControlMode::kFullyActuated : sim::ControlMode::kUnderactuated, tau);
    const char* axes[3] = {"RLL", "PIT", "YAW"};
    const double frd_sign[3] = {1.0, -1.0, -1.0};  // τ_FRD = (τx, −τy, −τz) of the FLU torque
    for (int a = 0; a < 3; ++a) {
      const Wrench w = plant.M_tt * ((plant.u_max - plant.u_min) * f[static_cast<std::size_t>(a)]);
      const double T = frd_sign[a] * w(kTx + a);  // torque per unit of ArduPilot's output
      const double J = plant.inertia_kgm2(a, a);
      const double k_rate = p.at(std::string("ATC_RAT_") + axes[a] + "_P") * T / J;
      const double ki_rate = p.at(std::string("ATC_RAT_") + axes[a] + "_I") * T / J;
      const double w0 = g.rate_bandwidth(a);
      ASSERT_GT(w0, 0.0) << b.name;
      const double q = 1.0 / tau - 2.0 * w0;
      // %.6g in the file, factors %.6f in the Lua: agreement to about 1e-5 relative.
      EXPECT_NEAR(k_rate, tau * (w0 * w0 + 2.0 * w0 * q), 2e-5 * k_rate) << b.name << " " << axes[a];
      EXPECT_NEAR(ki_rate, tau * w0 * w0 * q, 2e-5 * ki_rate) << b.name << " " << axes[a];
      // The poles themselves (the attitude loop left out: k_att = 0 adds a root at 0): −ω twice and
      // −(1/τ − 2ω). At the largest bandwidth, 1/(3τ), the three coincide, and a triple root moves
      // by the cube root of the coefficients' 1e-5 rounding: 5 % of ω.
      const Eigen::VectorXcd poles = sim::attitude_axis_poles(0.0, k_rate, ki_rate, tau);
      int placed = 0;
      for (Eigen::Index k = 0; k < poles.size(); ++k)
        placed += std::min(std::abs(poles(k) + w0), std::abs(poles(k) + q)) < 0.05 * w0 ? 1 : 0;
      EXPECT_EQ(placed, 3) << b.name << " " << axes[a] << ": poles " << poles.transpose();
      EXPECT_NEAR(p.at(std::string("ATC_ANG_") + axes[a] + "_P"), g.k_att(a), 1e-5 * g.k_att(a));
      EXPECT_EQ(p.at(std::string("ATC_RAT_") + axes[a] + "_D"), 0.0);
    }
  }
}

/// docs/flight.md's table of the built-ins' gains is what the export writes.
TEST(ArdupilotParams, TheDocumentedGainsAreCurrent) {
  std::ifstream f(std::string(DODECA_SOURCE_DIR) + "/docs/flight.md");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str(), begin = "<!-- ardupilot gains -->\n", end = "<!-- end ardupilot gains -->";
  const std::size_t a = text.find(begin), b = text.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  std::string table = "| configuration | FRAME_CLASS | MOT_THST_HOVER | ATC_RAT_*_P | ATC_RAT_*_I | ATC_ANG_*_P | "
                      "ATC_ACCEL_*_MAX (cdeg/s²) |\n|---|---|---|---|---|---|---|\n";
  for (const BuiltinInfo& info : builtin_list()) {
    std::map<std::string, std::string> p;
    std::istringstream in(api::export_config(builtin(info.name), {"ardupilot-params"}).text);
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      const std::size_t sp = line.find(' ');
      p[line.substr(0, sp)] = line.substr(sp + 1);
    }
    auto three = [&p](const std::string& pre, const std::string& suf, bool short_axes) {
      const char* l[3] = {"RLL", "PIT", "YAW"};
      const char* s[3] = {"R", "P", "Y"};
      return p[pre + (short_axes ? s[0] : l[0]) + suf] + " / " + p[pre + (short_axes ? s[1] : l[1]) + suf] + " / " +
             p[pre + (short_axes ? s[2] : l[2]) + suf];
    };
    table += "| " + info.name + " | " + p["FRAME_CLASS"] + " | " + p["MOT_THST_HOVER"] + " | " +
             three("ATC_RAT_", "_P", false) + " | " + three("ATC_RAT_", "_I", false) + " | " +
             three("ATC_ANG_", "_P", false) + " | " + three("ATC_ACCEL_", "_MAX", true) + " |\n";
  }
  EXPECT_EQ(text.substr(a + begin.size(), b - a - begin.size()), table) << "docs/flight.md: replace the table by\n"
                                                                          << table;
}

}  // namespace
}  // namespace dodeca
