// `dodeca render` and `dodeca report`: outputs, JSON contract, exit codes and exact messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/render/rotor_overlap.hpp"

namespace {

namespace fs = std::filesystem;
using dodeca::testing::read_file;
using dodeca::testing::run_cli;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dodeca_render_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

TEST(RenderCli, JsonReportsFileViewAndTheLibrarysOverlaps) {
  const fs::path out = scratch("tq.svg");
  const auto r = run_cli("render tetra-quad -o " + out.string() + " --view top --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], out.string());
  EXPECT_EQ(j["view"], "top");
  EXPECT_TRUE(fs::exists(out));
  const auto expected = dodeca::render::rotor_overlaps(dodeca::builtin("tetra-quad"));
  ASSERT_EQ(j["overlaps"].size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(j["overlaps"][k]["i"], expected[k].i);
    EXPECT_EQ(j["overlaps"][k]["j"], expected[k].j);
    EXPECT_NEAR(j["overlaps"][k]["fraction"].get<double>(), expected[k].fraction, 1e-12);
  }
  EXPECT_NE(read_file(out).find("<svg"), std::string::npos);
}

TEST(RenderCli, HumanOutputSaysWhereItWroteAndRespectsWidth) {
  const fs::path out = scratch("quad.png");
  const auto r = run_cli("render quadrotor -o " + out.string() + " --width 400 --no-labels");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + out.string() + " (iso view, 400 x "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no rotor-disc overlap in the top view"), std::string::npos) << r.out;
  // PNG signature and IHDR width (big-endian at byte 16).
  const std::string png = read_file(out);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const auto b = [&](int k) { return static_cast<unsigned>(static_cast<unsigned char>(png[static_cast<std::size_t>(k)])); };
  EXPECT_EQ((b(16) << 24) | (b(17) << 16) | (b(18) << 8) | b(19), 400u);
}

TEST(RenderCli, BadExtensionIsExit2WithMessage) {
  const auto r = run_cli("render quadrotor -o picture.jpg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "dodeca: error: output file 'picture.jpg': unsupported extension '.jpg' (expected .svg or .png)\n");
  EXPECT_FALSE(fs::exists("picture.jpg"));
}

TEST(RenderCli, BadViewIsExit2WithMessage) {
  const auto r = run_cli("render quadrotor -o " + scratch("v.svg").string() + " --view side");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "dodeca: error: --view: unknown view 'side' (expected iso, top or front)\n");
}

TEST(RenderCli, BadWidthIsExit2WithMessage) {
  const auto r = run_cli("render quadrotor -o " + scratch("w.svg").string() + " --width 50");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "dodeca: error: --width: 50 is out of range (allowed 200 to 8000 px)\n");
}

TEST(RenderCli, MissingOutputIsExit2) {
  const auto r = run_cli("render quadrotor");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--output is required"), std::string::npos) << r.err;
}

TEST(ReportCli, WritesASelfContainedPageWithTheOverviewAndItsPictures) {
  const fs::path dir = scratch("report");
  const auto r = run_cli("report --quick --out " + dir.string() + " --configs quadrotor,tetra-quad --json");
  // Every section of the quick report of these two vehicles succeeds (exit 4 would mean one failed).
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], (dir / "report.html").string());
  const std::string html = read_file(dir / "report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<style>"), std::string::npos);  // CSS inline
  EXPECT_EQ(html.find("<link"), std::string::npos);    // no external style sheet
  EXPECT_NE(html.find("<nav class=\"toc\">"), std::string::npos);
  EXPECT_NE(html.find("<section id=\"configurations\">"), std::string::npos);
  EXPECT_NE(html.find("href=\"#configurations\""), std::string::npos);
  // Every section is listed in the JSON; the exit code is 4 exactly when one failed, and then the page
  // has an error box and stderr names it.
  int failed = 0;
  bool overview_ok = false;
  for (const auto& s : j["sections"]) {
    if (!s["ok"].get<bool>()) {
      ++failed;
      EXPECT_NE(r.err.find("section '" + s["title"].get<std::string>() + "' failed"), std::string::npos) << r.err;
    }
    if (s["title"] == "Configurations") overview_ok = s["ok"].get<bool>();
  }
  EXPECT_TRUE(overview_ok);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(html.find("class=\"error-box\""), std::string::npos);
  for (const char* f : {"overview_quadrotor_iso.png", "overview_quadrotor_top.png", "overview_tetra-quad_iso.png",
                        "overview_tetra-quad_top.png"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_NE(html.find(std::string("src=\"") + f + "\""), std::string::npos) << f;
  }
  EXPECT_EQ(html.find("overview_hexarotor_iso.png"), std::string::npos);  // only the requested configs
}

TEST(ReportCli, UnknownConfigurationIsExit2BeforeAnythingRuns) {
  const fs::path dir = scratch("report-bad");
  const auto r = run_cli("report --quick --out " + dir.string() + " --configs quadrotor,no-such-thing");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no-such-thing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

}  // namespace
