// Exports, format by format: ArduPilot Lua (run under lua5.4 against a stub), PX4 parameters
// (warnings), URDF (liburdfdom), glTF (tinygltf). What each consumer rebuilds of the model, on every
// built-in and random configurations, is in tests/exports/.

#include <gtest/gtest.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/exports.hpp"

namespace dodeca::io {
namespace {

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("dodeca_io_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

/// Runs the exported script under Debian's lua5.4 with tests/io/ardupilot_stub.lua, which
/// defines MotorsMatrix / Motors_6DoF / motors and checks names, argument counts and ranges.
std::string run_lua(const std::string& script, int& status) {
  const std::string sp = tmp_path("frame.lua"), out = tmp_path("lua.out");
  write(sp, script);
  const std::string cmd = std::string("/usr/bin/lua5.4 ") + DODECA_SOURCE_DIR + "/tests/io/ardupilot_stub.lua " + sp +
                          " > " + out + " 2>&1";
  status = std::system(cmd.c_str());
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  std::remove(sp.c_str());
  std::remove(out.c_str());
  return ss.str();
}

/// Exports the Moore-Penrose mixer of a built-in to ArduPilot Lua, runs it against the scripting
/// stub, and expects the stub to report `motors_class` with one motor per module and the script
/// to set FRAME_CLASS `frame_class`.
void expect_lua_runs(const char* name, const std::string& motors_class, int frame_class) {
  const Configuration c = builtin(name);
  const ActuationMatrix M = actuation_matrix(c);
  const std::string lua = ardupilot_lua(c, dynamics::pseudo_inverse(M), degrees_of_freedom(M), "pinv");
  int st = 0;
  const std::string out = run_lua(lua, st);
  EXPECT_EQ(st, 0) << name << ": " << out;
  EXPECT_EQ(out, "OK " + motors_class + " " + std::to_string(c.size()) + "\n") << name;
  EXPECT_NE(lua.find("FRAME_CLASS " + std::to_string(frame_class)), std::string::npos) << name;
}

TEST(ArduPilot, FourDofScriptRunsAgainstTheScriptingStub) {
  for (const char* name : {"quadrotor", "tetra-quad", "array-4x4"}) expect_lua_runs(name, "MotorsMatrix", 15);
}

TEST(ArduPilot, SixDofScriptUsesMotors6DoF) {
  for (const char* name : {"hexarotor-6dof", "omni-12"}) expect_lua_runs(name, "Motors_6DoF", 16);
}

TEST(ArduPilot, StubRejectsAMalformedScript) {
  // The stub itself must be able to fail: a wrong argument count and an out-of-range factor.
  int st = 0;
  std::string out = run_lua("MotorsMatrix:add_motor_raw(0, 0.1, 0.2, 1)\n", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("add_motor_raw expects 5 arguments, got 4"), std::string::npos) << out;
  out = run_lua("MotorsMatrix:add_motor_raw(0, 1.5, 0.2, 0.1, 1)\nMotorsMatrix:set_throttle_factor(0, 1)\n"
                "assert(MotorsMatrix:init(1))\n", st);
  EXPECT_NE(st, 0);
  EXPECT_NE(out.find("roll factor out of range"), std::string::npos) << out;
}

TEST(ArduPilot, QuadrotorFactorsMatchTheXFrameSigns) {
  // Independent expectation from the geometry: in FRD, a motor on the right (y_FRD > 0) gets a
  // negative roll factor, a motor in front a positive pitch factor, a CCW motor a positive yaw factor.
  const Configuration c = builtin("quadrotor");
  const ActuationMatrix M = actuation_matrix(c);
  const std::string lua = ardupilot_lua(c, dynamics::pseudo_inverse(M), 4, "pinv");
  const std::regex re(R"(add_motor_raw\((\d+), ([-0-9.]+), ([-0-9.]+), ([-0-9.]+), (\d+)\))");
  int count = 0;
  for (auto it = std::sregex_iterator(lua.begin(), lua.end(), re); it != std::sregex_iterator(); ++it) {
    const int i = std::stoi((*it)[1]);
    const double roll = std::stod((*it)[2]), pitch = std::stod((*it)[3]), yaw = std::stod((*it)[4]);
    const Vector3 p = body_to_frd(c.position_m(i));
    if (std::abs(p.y()) > 1e-6) {
      EXPECT_EQ(roll < 0, p.y() > 0) << "motor " << i;
    }
    if (std::abs(p.x()) > 1e-6) {
      EXPECT_EQ(pitch > 0, p.x() > 0) << "motor " << i;
    }
    EXPECT_EQ(yaw > 0, c.spin(i) < 0) << "motor " << i;
    ++count;
  }
  EXPECT_EQ(count, 4);
}

TEST(ArduPilot, BadAllocationMatrixSizeNamesTheField) {
  const Configuration c = builtin("quadrotor");
  try {
    (void)ardupilot_lua(c, AllocationMatrix::Zero(3, 6), 4, "pinv");
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "allocation matrix: expected 4 rows (one per module), got 3");
  }
}

// PX4's effectiveness rebuilt from the parameters: tests/exports/flight_stacks_consumer_test.cpp.

TEST(Px4, WarnsWhenTheRotorCountExceedsPx4sMaximum) {
  std::vector<std::string> warnings;
  const std::string text = px4_params(builtin("array-4x4"), &warnings);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[1], "the configuration has 16 rotors but PX4 supports at most 12 (CA_ROTOR_COUNT); rotors 12..15 "
                         "are listed but PX4 will not accept them.");
  EXPECT_NE(text.find("# WARNING: PX4 computes its own control allocation"), std::string::npos);
}

TEST(Urdf, ParsesWithLiburdfdom) {
  for (const char* name : {"quadrotor", "tetra-hexadeca", "omni-12"}) {
    const Configuration c = builtin(name);
    const UrdfSummary s = parse_urdf(urdf(c));
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.links, 1 + c.size());  // base_link and the propellers
    EXPECT_EQ(s.joints, c.size());
    EXPECT_EQ(s.continuous_joints, c.size());
    EXPECT_NEAR(s.total_mass_kg, vehicle_mass(c), 1e-9);
  }
}

// Mass properties, rotor axes and spins read back by liburdfdom, MuJoCo and check_urdf:
// tests/exports/urdf_consumer_test.cpp.

TEST(Urdf, MalformedDocumentIsReported) {
  try {
    (void)parse_urdf("<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"></robot>");
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "urdf: liburdfdom could not parse the document");
  }
}

TEST(Gltf, LoadsWithTinygltfAndBoundsTheVehicle) {
  for (const char* name : {"quadrotor", "tetra-deca", "omni-12"}) {
    const Configuration c = builtin(name);
    const GltfSummary s = parse_gltf(gltf(c));
    EXPECT_EQ(s.meshes, 1);
    EXPECT_GE(s.primitives, 2);  // frames + at least one spin colour
    // 30 edges per module, 4 faces × 2 triangles each; discs 2 × 32 triangles per rotor.
    EXPECT_EQ(s.triangles, c.size() * (30 * 8 + 2 * 32)) << name;
    // Bounding box: the frames reach the circumradius around each module centre (and the
    // 5 mm tube half-width beyond it at most; the discs stay inside the circumradius).
    const double R = 1.258409 * c.params().inradius_m;
    Vector3 lo = Vector3::Constant(1e9), hi = -lo;
    for (int i = 0; i < c.size(); ++i) {
      lo = lo.cwiseMin(c.position_m(i) - Vector3::Constant(R + 0.006));
      hi = hi.cwiseMax(c.position_m(i) + Vector3::Constant(R + 0.006));
    }
    EXPECT_TRUE((s.min_B.array() >= lo.array()).all() && (s.max_B.array() <= hi.array()).all()) << name;
    // The vertical extent is at least the layer stack plus one inradius above and below.
    EXPECT_GT(s.max_B.z() - s.min_B.z(), (c.num_layers() - 1) * 1.677878 * c.params().inradius_m +
                                              2.0 * c.params().inradius_m - 1e-6) << name;
  }
}

TEST(Gltf, CorruptDocumentIsReported) {
  try {
    (void)parse_gltf("{\"asset\": {\"version\": \"2.0\"}, \"buffers\": [{\"byteLength\": 4}]}");
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()).rfind("gltf: tinygltf could not load the document: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace dodeca::io
