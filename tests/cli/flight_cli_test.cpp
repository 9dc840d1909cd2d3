// `dodeca simulate` and `dodeca export`: JSON contract (docs/cli.md), the CSV time series checked
// against the JSON statistics, the wake statement, failure reporting, exit codes and messages.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli_runner.hpp"

namespace {

using dodeca::testing::read_file;
using dodeca::testing::run_cli;
namespace fs = std::filesystem;

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() / ("dodeca_flight_cli_" + std::to_string(::getpid()) + "_" + name);
}

TEST(SimulateCli, HoverJsonContract) {
  const auto r = run_cli("simulate quadrotor --scenario hover --duration 6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"scenario", "duration_s", "stable", "mean_motor_input", "motor_input_std",
                        "max_position_error_m", "max_attitude_error_deg", "saturated_fraction", "failed_rotors"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["scenario"], "hover");
  EXPECT_EQ(j["duration_s"], 6.0);
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_TRUE(j["failed_rotors"].empty());
  // Table II: the quadrotor hovers near u = 0.30 (m g / (4 k_th) = 0.2998 with the prototype).
  EXPECT_NEAR(j["mean_motor_input"].get<double>(), 1.7 * 9.80665 / 55.6, 1e-3);
  EXPECT_FALSE(j["wake"]["enabled"].get<bool>());
}

TEST(SimulateCli, CsvTimeSeriesAgreesWithTheJsonStatistics) {
  const fs::path csv = tmp("yaw.csv");
  const auto r = run_cli("simulate tetra-quad --scenario yaw-step --duration 8 --json --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,x,y,z,x_ref,y_ref,z_ref,roll_deg,pitch_deg,yaw_deg,yaw_ref_deg,saturated,u0", 0), 0u);
  double max_yaw_err = 0.0, sum_u = 0.0;
  int count = 0, rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 16u);
    max_yaw_err = std::max(max_yaw_err, std::abs(v[9] - v[10]));
    if (v[0] >= 4.0) {  // statistics window: second half
      for (int k = 12; k < 16; ++k) sum_u += v[static_cast<std::size_t>(k)];
      count += 4;
    }
  }
  EXPECT_EQ(rows, 801);  // 100 Hz over 8 s, both ends
  // The CSV is sampled at 100 Hz, the JSON statistics at 1 kHz.
  EXPECT_NEAR(sum_u / count, j["mean_motor_input"].get<double>(), 2e-3);
  EXPECT_NEAR(max_yaw_err, j["max_yaw_error_deg"].get<double>(), 0.05);
  fs::remove(csv);
}

TEST(SimulateCli, WakeModelIsStatedWhenOn) {
  const auto r = run_cli("simulate tetra-deca --duration 6 --wake");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("rotor-wake thrust-loss model ON"), std::string::npos) << r.out;
  const auto off = run_cli("simulate tetra-deca --duration 6");
  EXPECT_EQ(off.out.find("rotor-wake"), std::string::npos) << off.out;
  const auto j = nlohmann::json::parse(run_cli("simulate tetra-deca --duration 6 --wake --json").out);
  EXPECT_TRUE(j["wake"]["enabled"].get<bool>());
  EXPECT_GT(j["mean_motor_input"].get<double>(), 0.31);
}

TEST(SimulateCli, PlotIsAPng) {
  const fs::path png = tmp("hover.png");
  const auto r = run_cli("simulate quadrotor --duration 3 --plot " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string data = read_file(png);
  ASSERT_GT(data.size(), 8u);
  EXPECT_EQ(data.substr(1, 3), "PNG");
  fs::remove(png);
}

TEST(SimulateCli, FailureScenarioReportsTheOutcome) {
  const auto a = nlohmann::json::parse(run_cli("simulate array-4x4 --scenario failure --duration 8 --json").out);
  EXPECT_TRUE(a["stable"].get<bool>()) << a["message"];
  EXPECT_EQ(a["failed_rotors"], nlohmann::json::array({0}));
  EXPECT_TRUE(a["reallocated"].get<bool>());
  const auto q = nlohmann::json::parse(run_cli("simulate quadrotor --scenario failure --duration 4 --json").out);
  EXPECT_FALSE(q["stable"].get<bool>());
  EXPECT_NE(q["message"].get<std::string>().find("cannot keep flying"), std::string::npos);
}

TEST(SimulateCli, BadInputExitsWithTwoAndNamesTheOption) {
  auto r = run_cli("simulate quadrotor --scenario loop");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--scenario: unknown scenario 'loop' (expected hover, step, yaw-step, translate or failure)"),
            std::string::npos)
      << r.err;
  r = run_cli("simulate quadrotor --duration -3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--duration: -3 is out of range (allowed 0.001 to 86400 s)"), std::string::npos) << r.err;
  r = run_cli("simulate quadrotor --scenario failure --failed-rotor 7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--failed-rotor: must be in [0, 3], got 7"), std::string::npos) << r.err;
  r = run_cli("simulate quadrotor --plot out.jpg --duration 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--plot: file name must end in .png or .svg, got 'out.jpg'"), std::string::npos) << r.err;
}

TEST(SimulateCli, EngineOptionChoosesTheIntegrator) {
  const auto mj = run_cli("simulate omni-12 --scenario step --duration 4 --engine mujoco --json");
  ASSERT_EQ(mj.exit_code, 0) << mj.err;
  const auto rk = run_cli("simulate omni-12 --scenario step --duration 4 --json");
  ASSERT_EQ(rk.exit_code, 0) << rk.err;
  const auto a = nlohmann::json::parse(mj.out), b = nlohmann::json::parse(rk.out);
  EXPECT_EQ(a["engine"], "mujoco");
  EXPECT_EQ(b["engine"], "rk4");
  EXPECT_TRUE(a["stable"].get<bool>());
  EXPECT_NEAR(a["max_position_error_m"].get<double>(), b["max_position_error_m"].get<double>(), 1e-4);
  const auto text = run_cli("simulate quadrotor --duration 1 --engine mujoco");
  EXPECT_NE(text.out.find("at 1000 Hz (MuJoCo)"), std::string::npos) << text.out;
  const auto bad = run_cli("simulate quadrotor --engine ode");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--engine: unknown engine 'ode' (expected rk4 or mujoco)"), std::string::npos) << bad.err;
}

TEST(ExportCli, EveryFormatWritesAValidatedFile) {
  struct Case {
    const char* config;
    const char* format;
    const char* needle;
  };
  for (const Case& c : {Case{"tetra-quad", "ardupilot-lua", "MotorsMatrix:add_motor_raw(3,"},
                        Case{"omni-12", "ardupilot-lua", "Motors_6DoF:add_motor(11,"},
                        Case{"hexarotor", "px4-params", "param set-default CA_ROTOR_COUNT 6"},
                        Case{"tetra-deca", "urdf", "<joint name=\"rotor_9_spin\" type=\"continuous\">"},
                        Case{"quadrotor", "gltf", "\"version\":\"2.0\""},
                        Case{"omni-12", "mjcf", "<general name=\"motor_11\" site=\"rotor_11\""},
                        Case{"tetra-quad", "sdf", "<motorNumber>3</motorNumber>"}}) {
    const fs::path out = tmp(std::string(c.config) + "." + c.format);
    const auto r = run_cli(std::string("export ") + c.config + " --format " + c.format + " -o " + out.string() + " --json");
    ASSERT_EQ(r.exit_code, 0) << c.format << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["file"], out.string());
    const std::string text = read_file(out);
    EXPECT_EQ(j["bytes"].get<std::size_t>(), text.size());
    EXPECT_NE(text.find(c.needle), std::string::npos) << c.format;
    fs::remove(out);
  }
}

TEST(ExportCli, CAllocatorIsTwoFilesInADirectory) {
  const fs::path dir = tmp("c_allocator") / "nested";
  fs::remove_all(dir.parent_path());
  auto r = run_cli("export omni-12 --format c --allocation ellipse -o " + dir.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], dir.string());
  ASSERT_EQ(j["files"].size(), 2u);
  std::size_t bytes = 0;
  for (const auto& f : j["files"]) bytes += read_file(f["file"].get<std::string>()).size();
  EXPECT_EQ(j["bytes"].get<std::size_t>(), bytes);
  EXPECT_EQ(j["files"][0]["file"], (dir / "dodeca_allocator.h").string());
  EXPECT_EQ(j["allocation"], "ellipse");
  EXPECT_EQ(j["precision"], "float");
  EXPECT_NE(read_file(dir / "dodeca_allocator.h").find("allocation matrix C: ellipse; precision: float"), std::string::npos);
  r = run_cli("export quadrotor --format c --precision double -o " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("to " + dir.string() + ": dodeca_allocator.h dodeca_allocator.c [C99, double"), std::string::npos)
      << r.out;
  r = run_cli("export quadrotor --format c --precision half -o " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--precision: unknown precision 'half' (expected float or double)"), std::string::npos) << r.err;
  r = run_cli("export quadrotor --format urdf --precision double -o " + tmp("q.urdf").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--precision: only for --format c"), std::string::npos) << r.err;
  r = run_cli("export quadrotor --format c -o " + (dir / "dodeca_allocator.h").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not a directory"), std::string::npos) << r.err;
  fs::remove_all(dir.parent_path());
}

TEST(ExportCli, ArduPilotScriptRunsUnderLua) {
  const fs::path out = tmp("frame.lua");
  ASSERT_EQ(run_cli("export tetra-hexadeca --format ardupilot-lua -o " + out.string()).exit_code, 0);
  const fs::path log = tmp("lua.log");
  const std::string cmd = std::string("/usr/bin/lua5.4 ") + DODECA_SOURCE_DIR + "/tests/io/ardupilot_stub.lua " +
                          out.string() + " > " + log.string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_file(log);
  EXPECT_EQ(read_file(log), "OK MotorsMatrix 16\n");
  fs::remove(out);
  fs::remove(log);
}

TEST(ExportCli, SimulatorFormatsSayWhoReadThemBack) {
  const fs::path out = tmp("omni.xml");
  auto r = run_cli("export omni-12 --format mjcf -o " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["validation"], "loaded by MuJoCo 2.2.2: 13 bodies, 12 actuators");
  r = run_cli("export array-4x4 --format sdf -o " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["validation"], "loaded by libsdformat: 17 links, 16 joints, 16 motor plugins");
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("PX4's gz SITL drives at most 12"), std::string::npos);
  fs::remove(out);
}

TEST(ExportCli, Px4WarningAndBadFormat) {
  const fs::path out = tmp("a.params");
  const auto r = run_cli("export array-4x4 --format px4-params -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("warning: the configuration has 16 rotors but PX4 supports at most 12"), std::string::npos)
      << r.out;
  fs::remove(out);
  const auto b = run_cli("export quadrotor --format stl -o " + out.string());
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("--format: unknown format 'stl' (expected ardupilot-lua, ardupilot-params, px4-params, urdf, gltf, mjcf, sdf or c)"),
            std::string::npos)
      << b.err;
}

}  // namespace
