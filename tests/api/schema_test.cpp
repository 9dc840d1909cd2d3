// The request schema: one spelling rule, one default, one check for every front end, and the
// option tables of docs/cli.md generated from it (this test keeps them current).

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "dodeca/api/allocate.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/api/render.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/api/sitl.hpp"
#include "dodeca/api/structure.hpp"
#include "dodeca/status.hpp"
#include "../support/input_error.hpp"

namespace dodeca::api {
namespace {

using dodeca::test_support::input_error_of;

TEST(Schema, SpellingFollowsOneRule) {
  EXPECT_EQ(cli_flag("payload_kg"), "--payload-kg");
  const auto& s = simulate_schema();
  for (const auto& f : s.fields) {
    EXPECT_EQ(f.info.name.find('-'), std::string::npos) << f.info.name;  // snake_case keys
    EXPECT_EQ(spelled(f.info, FrontEnd::kHttp), f.info.name);
    EXPECT_EQ(spelled(f.info, FrontEnd::kPython), f.info.name);
  }
  ASSERT_NE(s.find("payload"), nullptr);  // the CLI's and Python's old spelling stays an alias
  EXPECT_EQ(s.find("payload")->info.name, "payload_kg");
  EXPECT_EQ(s.find("no_such_option"), nullptr);
}

TEST(Schema, DefaultsAreTheRequestsInitialisers) {
  const nlohmann::json d = simulate_schema().defaults();
  const SimulateRequest r;
  EXPECT_EQ(d["scenario"], r.scenario);
  EXPECT_EQ(d["dt"], r.dt);
  EXPECT_EQ(d["motor_tau"], r.motor_tau);
  EXPECT_EQ(d["engine"], "rk4");
  EXPECT_TRUE(d["duration"].is_null());
  EXPECT_TRUE(d["wind"].is_null());
  EXPECT_EQ(d.size(), simulate_schema().fields.size());
}

TEST(Schema, EveryFrontEndGetsTheSameChecksNamingWhatItTyped) {
  SimulateRequest q;
  const auto& s = simulate_schema();
  // HTTP / Python (JSON values) and the CLI (text) parse into the same members.
  read_json_object(q, s, {{"duration", 3}, {"wind", {1, 0.5, 0}}, {"payload", 0.5}, {"seed", 7}}, FrontEnd::kHttp);
  EXPECT_EQ(*q.duration, 3.0);
  EXPECT_EQ(*q.wind, Vector3(1, 0.5, 0));
  EXPECT_EQ(q.payload_kg, 0.5);
  EXPECT_EQ(q.seed, 7u);
  set_from_text(s.find("wind")->in(q), s.find("wind")->info, "2,0,-1", "--wind");
  EXPECT_EQ(*q.wind, Vector3(2, 0, -1));
  EXPECT_EQ(input_error_of([&] { read_json_object(q, s, {{"duration", -3}}, FrontEnd::kHttp); }),
            "duration: -3 is out of range (allowed 0.001 to 86400 s)");
  EXPECT_EQ(input_error_of([&] { set_from_text(s.find("duration")->in(q), s.find("duration")->info, "-3", "--duration"); }),
            "--duration: -3 is out of range (allowed 0.001 to 86400 s)");
  EXPECT_EQ(input_error_of([&] { read_json_object(q, s, {{"scenario", "loop"}}, FrontEnd::kHttp); }),
            "scenario: unknown scenario 'loop' (expected hover, step, yaw-step, translate or failure)");
  EXPECT_EQ(input_error_of([&] { read_json_object(q, s, {{"failed_rotor", 1.5}}, FrontEnd::kHttp); }),
            "failed_rotor: expected an integer, got 1.5");
  EXPECT_EQ(input_error_of([&] { read_json_object(q, s, {{"dt", "fast"}}, FrontEnd::kHttp); }),
            "dt: expected a number, got string");
  EXPECT_EQ(input_error_of([&] { set_from_text(s.find("dt")->in(q), s.find("dt")->info, "1e-3x", "--dt"); }),
            "--dt: expected a finite number, got '1e-3x'");
  EXPECT_EQ(input_error_of([&] { set_from_text(s.find("seed")->in(q), s.find("seed")->info, "-1", "--seed"); }),
            "--seed: -1 is out of range (allowed 0 to 18446744073709551615)");
  EXPECT_EQ(input_error_of([&] { set_from_text(s.find("duration")->in(q), s.find("duration")->info, "nan", "--duration"); }),
            "--duration: nan is out of range (allowed 0.001 to 86400 s)");
  EXPECT_EQ(input_error_of([&] { read_json_object(q, s, {{"wind", {1, 2}}}, FrontEnd::kHttp); }),
            "wind: expected 3 numbers (N, inertial frame), got 2");
  const std::string unknown = input_error_of([&] { read_json_object(q, s, {{"speed", 1}}, FrontEnd::kHttp, {"config"}); });
  EXPECT_EQ(unknown.rfind("speed: unknown key (expected config, scenario, duration, ", 0), 0u) << unknown;
  // A null leaves an optional as it was asked: empty.
  read_json_object(q, s, {{"wind", nullptr}}, FrontEnd::kHttp);
  EXPECT_FALSE(q.wind.has_value());
}

/// The text between "<!-- options: VERB -->" and "<!-- end options -->" in docs/cli.md.
std::string documented_table(const std::string& verb) {
  std::ifstream f(std::string(DODECA_SOURCE_DIR) + "/docs/cli.md");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str(), begin = "<!-- options: " + verb + " -->\n", end = "<!-- end options -->";
  const std::size_t a = text.find(begin);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find(end, a);
  return text.substr(a + begin.size(), b - a - begin.size());
}

TEST(Schema, MatricesAndVectorsReadAsLists) {
  AllocateRequest q;
  const auto& s = allocate_schema();
  read_json_object(q, s, {{"sigma", {1, 2, 3, 4, 5, 6}}, {"hover_input", {0.3, 0.3}}, {"max_iter", 50}}, FrontEnd::kHttp);
  EXPECT_EQ(q.sigma->diagonal(), (Wrench() << 1, 2, 3, 4, 5, 6).finished());
  EXPECT_EQ(q.sigma->sum(), 21.0);  // the diagonal only
  EXPECT_EQ(q.hover_input->size(), 2);
  EXPECT_EQ(q.max_iterations, 50);  // through its older spelling
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) rows.push_back({r, 1, 1, 1, 1, 1});
  read_json_object(q, s, {{"sigma", rows}}, FrontEnd::kHttp);  // nested rows, as numpy's tolist()
  EXPECT_EQ((*q.sigma)(3, 0), 3.0);
  EXPECT_EQ(input_error_of([&] { read_json_object(q, s, {{"sigma", {1, 2, 3}}}, FrontEnd::kHttp); }),
            "sigma: expected 6 variances (diagonal) or 36 entries (row-major 6x6), got 3 numbers");
  EXPECT_EQ(input_error_of([&] { set_from_text(s.find("sigma")->in(q), s.find("sigma")->info, "1,1,1,1,1,inf", "--sigma"); }),
            "--sigma: inf is out of range (allowed -1000000000000 to 1000000000000 SI units squared)");
  // null leaves a non-optional field at its default (Python's None, a null HTTP key).
  read_json_object(q, s, {{"solver", nullptr}}, FrontEnd::kHttp);
  EXPECT_EQ(q.solver, AllocateRequest{}.solver);
}

TEST(Schema, RoundsFollowTheIterationsRuleOnEveryReader) {
  const auto& s = optimize_schema();
  auto http = [&s](const nlohmann::json& body) {
    OptimizeRequest q;
    read_json_object(q, s, body, FrontEnd::kHttp);
    return q;
  };
  EXPECT_EQ(http(nlohmann::json::object()).rounds, 0);  // the anytime search
  EXPECT_EQ(http({{"iterations", 500}}).rounds, 1);      // a reproducible run
  EXPECT_EQ(http({{"iterations", 500}, {"rounds", 3}}).rounds, 3);
  EXPECT_EQ(http({{"rounds", nullptr}, {"iterations", nullptr}}).rounds, 0);  // null is not given
  EXPECT_EQ(http({{"rounds", 0}, {"iterations", 500}}).rounds, 0);
}

TEST(Schema, AuthorityBoundsReadAsListsObjectsAndText) {
  const auto& s = optimize_schema();
  const Field<OptimizeRequest>& f = *s.find("min_authority");
  OptimizeRequest a, b, c;
  set_from_json(f.in(a), f.info, {"tz=0.5", "fz=10"}, "min_authority");
  set_from_json(f.in(b), f.info, {{"fz", 10}, {"tz", 0.5}}, "min_authority");
  set_from_text(f.in(c), f.info, "tz=0.5,fz=10", "--min-authority");
  ASSERT_EQ(a.min_authority.size(), 2u);
  ASSERT_EQ(b.min_authority.size(), 2u);
  ASSERT_EQ(c.min_authority.size(), 2u);
  EXPECT_EQ(a.min_authority[0].axis, allocation::Subspace::kTz);
  EXPECT_EQ(a.min_authority[1].value, 10.0);
  EXPECT_EQ(c.min_authority[0].axis, a.min_authority[0].axis);
  EXPECT_EQ(b.min_authority[0].axis, allocation::Subspace::kFz);  // an object's keys in their sorted order
  EXPECT_EQ(value_json(f.in(a)), nlohmann::json({"tz=0.5", "fz=10"}));
  EXPECT_EQ(input_error_of([&] { set_from_text(f.in(a), f.info, "spin=3", "--min-authority"); }),
            "--min-authority: spin=3: unknown axis 'spin' (expected thrust_3d, torque_3d, fx, fy, fz, tx, ty or tz)");
  EXPECT_EQ(input_error_of([&] { set_from_json(f.in(a), f.info, {{"tz", 2e6}}, "min_authority"); }),
            "min_authority: 2e+06 is out of range (allowed 0 to 1000000 N or N m)");
  EXPECT_EQ(input_error_of([&] { set_from_json(f.in(a), f.info, 3, "min_authority"); }),
            "min_authority: expected a list of \"AXIS=VALUE\" or an {axis: value} object, got 3");
}

TEST(Schema, CrossFieldChecksAndOlderSpellings) {
  ExportRequest q;
  EXPECT_EQ(input_error_of([&] {
              read_json_object(q, export_schema(), {{"format", "urdf"}, {"precision", "double"}}, FrontEnd::kHttp);
            }),
            "--precision: only for --format c (the generated C allocator), not urdf");
  EXPECT_EQ(respelled("--precision: only for --format c", FrontEnd::kHttp), "precision: only for --format c");
  ExportRequest c;
  read_json_object(c, export_schema(), {{"format", "c"}, {"precision", "double"}}, FrontEnd::kHttp);
  EXPECT_EQ(c.precision, "double");
  OptimizeRequest o;
  read_json_object(o, optimize_schema(), {{"hover_input", "uniform"}}, FrontEnd::kHttp);  // the CLI's older --hover-input
  EXPECT_EQ(o.hover, "uniform");
  EXPECT_EQ(input_error_of([&] { read_json_object(o, optimize_schema(), {{"hover", "max"}}, FrontEnd::kHttp); }),
            "hover: unknown hover 'max' (expected min-norm or uniform)");
}

TEST(Schema, DocsTablesAreCurrent) {
  EXPECT_EQ(documented_table("simulate"), options_table(simulate_schema()))
      << "docs/cli.md: replace the simulate table by\n"
      << options_table(simulate_schema());
  EXPECT_EQ(documented_table("allocate"), options_table(allocate_schema()))
      << "docs/cli.md: replace the allocate table by\n"
      << options_table(allocate_schema());
  EXPECT_EQ(documented_table("structure"), options_table(structure_schema()))
      << "docs/cli.md: replace the structure table by\n"
      << options_table(structure_schema());
  EXPECT_EQ(documented_table("optimize"), options_table(optimize_schema()))
      << "docs/cli.md: replace the optimize table by\n"
      << options_table(optimize_schema());
  EXPECT_EQ(documented_table("export"), options_table(export_schema()))
      << "docs/cli.md: replace the export table by\n"
      << options_table(export_schema());
  EXPECT_EQ(documented_table("render"), options_table(render_schema()))
      << "docs/cli.md: replace the render table by\n"
      << options_table(render_schema());
  EXPECT_EQ(documented_table("sitl"), options_table(sitl_schema()))
      << "docs/cli.md: replace the sitl table by\n"
      << options_table(sitl_schema());
}

}  // namespace
}  // namespace dodeca::api
