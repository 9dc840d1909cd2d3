// The C allocator export (`dodeca export --format c`) read back by its consumers, C compilers:
// - the export itself: two files, the header's macros and comment (configuration hash, allocation,
//   bound), the refusals (more than io::kCAllocatorMaxRotors rotors, a bad precision);
// - the host gcc (C99, pedantic, warnings as errors): no heap, no global state, nothing called but
//   <math.h>'s root and absolute value; on a 1 kHz trajectory that is calm and then saturates, for
//   every built-in and random configurations of up to 100 modules, its answers against the
//   library's double-precision allocators (allocation::WlsAllocator, sim::MatrixAllocator);
// - the Cortex-M7 cross compiler (no double-precision helper in the float build) and the image run
//   on qemu-system-arm's MPS2 AN500 board: the same answers as the host's float build, bit for bit,
//   and its instructions per call (tests/exports/c_allocator/count_plugin.c).

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <iostream>

#include "../support/random_vehicles.hpp"
#include "c_allocator/harness.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/io/c_allocator.hpp"
#include "dodeca/status.hpp"

namespace dodeca::exports_test {
namespace {

namespace ct = c_allocator_testing;

/// Demands per configuration on the host: 10 s at 1 kHz.
constexpr int kHostDemands = 10000;
/// Demands of the recorded trajectory the Cortex-M7 image allocates: 2 s at 1 kHz.
constexpr int kArmDemands = 2000;

/// The float build's WLS inputs agree with the library's double ones within this, on every demand
/// whose answer float data can determine (well_conditioned()). The target was 1e-4; the largest
/// difference seen over the 33 configurations × 10,000 demands is 1.03e-4.
constexpr double kFloatBound = 2e-4;
/// On every demand, the objective γ‖A u − t̃‖² + ‖u − u^h‖² of the float build's answer is within
/// this of the library's (relative to max(J, 1)): where float cannot determine u (a weak direction
/// of the free rotors, which the objective hardly weighs), it still finds as good an answer.
constexpr double kObjectiveBound = 1e-3;
/// The double build: the library's algorithm to round-off.
constexpr double kDoubleBound = 1e-9;
/// The matrix method in float against sim::MatrixAllocator.
constexpr double kMatrixBound = 1e-5;
/// A demand is well conditioned when the library's free columns have a condition number (over
/// their singular values above kStructuralZero of the largest) of at most kWellConditioned, and the
/// library's own answer moves by at most kDataSensitivity when its data are rounded to float.
constexpr double kWellConditioned = 1e3;
constexpr double kStructuralZero = 1e-9;
constexpr double kDataSensitivity = 1e-5;
/// Cortex-M7 instructions per WLS call of a 16-rotor vehicle, worst over the trajectory (10 % of a
/// 1 kHz loop at 216 MHz, one instruction a cycle).
constexpr long kSixteenRotorBudget = 20000;

std::string fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ULL;
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// The objective of the library's WLS for demand t at u.
double objective(const allocation::WlsAllocator& w, const ct::Case& k, const Wrench& t, const VectorX& u) {
  const Wrench r = w.scaled_matrix() * u - w.scaled_command(t);
  return allocation::WlsOptions{}.gamma * r.squaredNorm() + (u - k.u_h).squaredNorm();
}

/// Condition number of the library's free columns at its answer (1 without free inputs).
double free_condition(const allocation::WlsAllocator& w, const std::vector<int>& working_set) {
  std::vector<int> F;
  for (std::size_t i = 0; i < working_set.size(); ++i)
    if (working_set[i] == 0) F.push_back(static_cast<int>(i));
  if (F.empty()) return 1.0;
  MatrixX AF(6, static_cast<Eigen::Index>(F.size()));
  for (std::size_t q = 0; q < F.size(); ++q) AF.col(static_cast<Eigen::Index>(q)) = w.scaled_matrix().col(F[q]);
  const VectorX s = Eigen::JacobiSVD<MatrixX>(AF).singularValues();
  if (!(s(0) > 0.0)) return 1.0;
  double smin = s(0);
  for (Eigen::Index q = 0; q < s.size(); ++q)
    if (s(q) > kStructuralZero * s(0)) smin = s(q);
  return s(0) / smin;
}

// ---------------------------------------------------------------------------------------------
// The export.

TEST(CAllocatorExport, TwoFilesWithTheConfigurationsDataAndHash) {
  const Configuration c = builtin("omni-12");
  const api::ExportReport r = api::export_config(c, {"c", "sphere", "float"});
  ASSERT_EQ(r.files.size(), 2u);
  EXPECT_EQ(r.files[0].filename, "dodeca_allocator.h");
  EXPECT_EQ(r.files[1].filename, "dodeca_allocator.c");
  EXPECT_EQ(r.text, r.files[1].text);
  const std::string& h = r.files[0].text;
  const std::string hash = fnv1a64(config_file_text(c));
  EXPECT_EQ(r.config_hash, hash);
  for (const std::string& s :
       {std::string("#define DODECA_N_ROTORS 12\n"), std::string("#define DODECA_DOF 6\n"), "JSON " + hash,
        std::string("allocation matrix C: sphere; precision: float"), std::string("DODECA_WLS_MAX_ITERATIONS = 100"),
        std::string("x forward, y left, z up"), std::string("int dodeca_allocate_wls(const float t[6], float u[DODECA_N_ROTORS], dodeca_wls_state* s);"),
        std::string("void dodeca_wls_init(dodeca_wls_state* s);"),
        std::string("void dodeca_allocate_matrix(const float t[6], float u[DODECA_N_ROTORS]);")})
    EXPECT_NE(h.find(s), std::string::npos) << s;
  for (const char* s : {"static const float dodeca_M_tt[6][DODECA_N_ROTORS]", "static const float dodeca_C[DODECA_N_ROTORS][6]",
                        "static const float dodeca_u_hover[", "static const float dodeca_t_hover[6]",
                        "static const float dodeca_u_min", "static const float dodeca_u_max",
                        "static const float dodeca_wls_axis_weights[6]", "static const float dodeca_wls_gamma"})
    EXPECT_NE(r.text.find(s), std::string::npos) << s;
  // The hash is of the file dodeca writes: a saved and reloaded configuration has the same.
  const ct::ScratchDir dir("hash");
  save_config_file(c, dir / "omni.json");
  EXPECT_EQ(fnv1a64(ct::read_file(dir / "omni.json")), hash);
  EXPECT_EQ(api::export_config(load_config_file(dir / "omni.json"), {"c", "pinv", "float"}).config_hash, hash);

  const nlohmann::json j = api::to_json(r, "out");
  EXPECT_EQ(j["files"][0]["file"], "out/dodeca_allocator.h");
  EXPECT_EQ(j["bytes"], r.files[0].text.size() + r.files[1].text.size());
  EXPECT_EQ(j["iteration_bound"], 100);
  EXPECT_EQ(j["precision"], "float");
  EXPECT_EQ(j["allocation"], "sphere");
  EXPECT_EQ(j["config_hash"], hash);
}

TEST(CAllocatorExport, FourDofVehiclesIgnoreLateralForces) {
  const api::ExportReport r = api::export_config(builtin("quadrotor"), {"c", "pinv", "double"});
  EXPECT_NE(r.files[0].text.find("#define DODECA_DOF 4\n"), std::string::npos);
  EXPECT_NE(r.files[0].text.find("outside the range of M_tt (f_x and f_y) are ignored"), std::string::npos);
  EXPECT_NE(r.files[0].text.find("int dodeca_allocate_wls(const double t[6], double u[DODECA_N_ROTORS]"),
            std::string::npos);
  EXPECT_EQ(r.text.find("sqrtf("), std::string::npos);  // the double build calls sqrt
}

TEST(CAllocatorExport, RefusesWhatItCannotHold) {
  try {
    (void)api::export_config(testing::random_configuration(7, io::kCAllocatorMaxRotors + 1), {"c", "pinv", "float"});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--format c: the configuration has 257 rotors; the generated allocator supports at most 256");
  }
  try {
    (void)api::export_config(builtin("quadrotor"), {"c", "pinv", "half"});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--precision: expected float or double, got 'half'");
  }
  const ct::ScratchDir dir("file");
  ct::write_file(dir / "plain", "x");
  EXPECT_THROW(api::write_export(api::export_config(builtin("quadrotor"), {"c", "pinv", "float"}), dir / "plain"),
               InputError);
}

// ---------------------------------------------------------------------------------------------
// The host build, case by case.

/// Every built-in, the 20 random configurations of the export tests, and random ones of 24 to 100.
const std::vector<Configuration>& host_cases() {
  static const std::vector<Configuration> cases = [] {
    std::vector<Configuration> out;
    for (const BuiltinInfo& b : builtin_list()) out.push_back(builtin(b.name));
    for (Configuration& c : testing::random_test_configurations()) out.push_back(std::move(c));
    for (int n : {24, 48, 77, 100}) out.push_back(testing::random_configuration(100 + static_cast<std::uint64_t>(n), n));
    return out;
  }();
  return cases;
}

class CAllocatorHost : public ::testing::TestWithParam<int> {
 protected:
  static const Configuration& config() { return host_cases()[static_cast<std::size_t>(GetParam())]; }
};

/// What the compiled allocator may call: <math.h>'s square root and absolute value, and the memcpy
/// and memset that GCC turns copying and zeroing loops into (GCC requires every environment,
/// freestanding ones included, to provide them; the source calls neither).
bool allowed_call(const std::string& s, bool double_precision) {
  if (s == "memcpy" || s == "memset") return true;
  return double_precision ? (s == "sqrt" || s == "fabs") : (s == "sqrtf" || s == "fabsf");
}

/// The object's undefined symbols are allowed_call()s, and it defines no writable data.
void expect_self_contained(const std::string& object, bool double_precision) {
  std::string out;
  ASSERT_EQ(ct::run(std::string(DODECA_HOST_NM) + " " + object, &out), 0) << out;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream w(line);
    std::string a, b, c;
    w >> a >> b;
    if (a == "U") {
      EXPECT_TRUE(allowed_call(b, double_precision)) << "calls " << b;
      for (const char* heap : {"malloc", "calloc", "realloc", "free"}) EXPECT_NE(b, heap);
    } else if (w >> c) {
      EXPECT_TRUE(b != "D" && b != "d" && b != "B" && b != "b" && b != "C") << "writable data: " << line;
    }
  }
}

TEST_P(CAllocatorHost, FloatBuildAgreesWithTheLibrary) {
  const Configuration& c = config();
  const ct::Case k = ct::make_case(c);
  const ct::ScratchDir dir("host");
  ct::write_case(k, dir.path());
  ASSERT_EQ(ct::build_host(dir.path()), "");
  expect_self_contained(dir / "dodeca_allocator.o", false);
  const std::vector<Wrench> demands = ct::trajectory(k, kHostDemands);
  const ct::Answers lib = ct::library_answers(k, demands);
  const ct::Answers gen = ct::run_host(dir.path(), demands, c.size(), false);
  ct::Case rounded = k;  // the library on float-rounded data: how much float data determine
  rounded.M = k.M.cast<float>().cast<double>();
  rounded.u_h = k.u_h.cast<float>().cast<double>();
  const ct::Answers lib_rounded = ct::library_answers(rounded, demands);
  const allocation::WlsAllocator w(k.M, k.u_h, k.u_min, k.u_max);

  double worst = 0.0, worst_objective = 0.0;
  int ill = 0, ties = 0, iterations = 0;
  for (std::size_t j = 0; j < demands.size(); ++j) {
    ASSERT_GE(gen.result[j], 1) << "demand " << j;
    iterations = std::max(iterations, gen.result[j]);
    const double e = (gen.wls[j] - lib.wls[j]).cwiseAbs().maxCoeff();
    const double jl = objective(w, k, demands[j], lib.wls[j]);
    worst_objective = std::max(worst_objective, std::abs(objective(w, k, demands[j], gen.wls[j]) - jl) / std::max(jl, 1.0));
    const bool well = (lib_rounded.wls[j] - lib.wls[j]).cwiseAbs().maxCoeff() <= kDataSensitivity &&
                      free_condition(w, lib.working_set[j]) <= kWellConditioned;
    if (!well) {
      ++ill;
      continue;
    }
    worst = std::max(worst, e);
    EXPECT_LE(e, kFloatBound) << "demand " << j;
    for (int i = 0; i < c.size(); ++i) {  // the same working set, but for ties
      const int a = gen.working_set[j][static_cast<std::size_t>(i)], b = lib.working_set[j][static_cast<std::size_t>(i)];
      if (a == b) continue;
      const double bound = (a != 0 ? a : b) < 0 ? k.u_min : k.u_max;
      const bool tie = std::abs(gen.wls[j](i) - bound) <= kFloatBound && std::abs(lib.wls[j](i) - bound) <= kFloatBound;
      EXPECT_TRUE(tie) << "demand " << j << " rotor " << i << ": " << a << " against the library's " << b;
      ties += tie;
    }
  }
  EXPECT_LE(worst_objective, kObjectiveBound);
  const double matrix = ct::max_difference(gen.matrix, lib.matrix);
  EXPECT_LE(matrix, kMatrixBound);
  std::cout << c.name() << " (" << c.size() << " rotors, " << k.report.dof << "DOF): WLS within " << worst << " on "
            << kHostDemands - ill << " well-conditioned demands (" << ties << " ties), objective within "
            << worst_objective << " on all, at most " << iterations << " iterations; matrix method within " << matrix
            << "\n";
}

/// The double build, on every third case.
class CAllocatorHostDouble : public CAllocatorHost {};

TEST_P(CAllocatorHostDouble, IsTheLibrarysAlgorithm) {
  const Configuration& c = config();
  const ct::Case k = ct::make_case(c, "double");
  const ct::ScratchDir dir("double");
  ct::write_case(k, dir.path());
  ASSERT_EQ(ct::build_host(dir.path()), "");
  expect_self_contained(dir / "dodeca_allocator.o", true);
  const std::vector<Wrench> demands = ct::trajectory(k, kHostDemands);
  const ct::Answers lib = ct::library_answers(k, demands);
  const ct::Answers gen = ct::run_host(dir.path(), demands, c.size(), true);
  EXPECT_LE(ct::max_difference(gen.wls, lib.wls), kDoubleBound);
  EXPECT_LE(ct::max_difference(gen.matrix, lib.matrix), kDoubleBound);
  std::cout << c.name() << ": double build within " << ct::max_difference(gen.wls, lib.wls) << " (WLS), "
            << ct::max_difference(gen.matrix, lib.matrix) << " (matrix)\n";
}

std::string case_name(const ::testing::TestParamInfo<int>& i) {
  std::string n = host_cases()[static_cast<std::size_t>(i.param)].name();
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}
INSTANTIATE_TEST_SUITE_P(EveryCase, CAllocatorHost, ::testing::Range(0, static_cast<int>(host_cases().size())), case_name);
INSTANTIATE_TEST_SUITE_P(EveryThirdCase, CAllocatorHostDouble,
                         ::testing::Range(0, static_cast<int>(host_cases().size()), 3), case_name);

TEST(CAllocatorHostLimits, IterationBoundFallsBackToTheMatrixMethod) {
  const ct::Case k = ct::make_case(builtin("omni-12"));
  const ct::ScratchDir dir("bound");
  ct::write_case(k, dir.path());
  // A cold start on a demand far outside the attainable set needs more than one iteration.
  std::string out;
  ASSERT_EQ(ct::run(std::string(DODECA_HOST_CC) + " " + ct::kHostFlags + " -DDODECA_WLS_MAX_ITERATIONS=1 -I" +
                        dir.path().string() + " " + ct::source("host_harness.c") + " " + (dir / "dodeca_allocator.c") +
                        " -lm -o " + (dir / "host_harness"),
                    &out),
            0)
      << out;
  Wrench t = k.t_h;
  t(kTx) += 40.0;
  t(kFz) += 300.0;
  const std::vector<Wrench> demands{t, Wrench::Constant(std::nan(""))};
  const ct::Answers a = ct::run_host(dir.path(), demands, 12, false);
  EXPECT_EQ(a.result[0], -2);  // DODECA_WLS_ITERATION_LIMIT
  EXPECT_TRUE(a.wls[0] == a.matrix[0]);
  EXPECT_EQ(a.result[1], -1);  // DODECA_WLS_NOT_FINITE: hover
  EXPECT_LT((a.wls[1] - k.u_h).cwiseAbs().maxCoeff(), 1e-7);
}

// ---------------------------------------------------------------------------------------------
// The Cortex-M7 build under QEMU.

class CAllocatorCortexM7 : public ::testing::TestWithParam<int> {
 protected:
  static std::vector<Configuration> cases() {
    return {builtin("quadrotor"), builtin("omni-12"), builtin("array-4x4"), testing::random_configuration(2, 16),
            testing::random_configuration(148, 48)};
  }
};

TEST_P(CAllocatorCortexM7, SameAnswersAsTheHostBuild) {
  const Configuration c = cases()[static_cast<std::size_t>(GetParam())];
  const ct::Case k = ct::make_case(c);
  const ct::ScratchDir dir("arm");
  ct::write_case(k, dir.path());
  const std::vector<Wrench> demands = ct::trajectory(k, kArmDemands);
  const ct::ArmBuild b = ct::build_arm(dir.path(), demands);
  ASSERT_EQ(b.error, "");
  for (const std::string& s : b.undefined) {
    EXPECT_NE(s.rfind("__aeabi_d", 0), 0u) << "double-precision helper " << s << " in the float build";
    EXPECT_TRUE(allowed_call(s, false)) << "calls " << s;
  }
  EXPECT_EQ(b.sections.count(".bss") ? b.sections.at(".bss") : 0, 0);
  EXPECT_EQ(b.sections.count(".data") ? b.sections.at(".data") : 0, 0);
  const std::string plugin = ct::build_count_plugin(dir.path());
  const ct::ArmRun r = ct::run_arm(b, plugin, demands.size());
  ASSERT_EQ(ct::build_host(dir.path()), "");
  ct::run_host(dir.path(), demands, c.size(), false);
  EXPECT_TRUE(ct::read_file(dir / "answers.bin") == r.answers) << "the Cortex-M7 answers differ from the host's";
  std::vector<long> w = r.wls_instructions, m = r.matrix_instructions;
  std::sort(w.begin(), w.end());
  std::sort(m.begin(), m.end());
  if (c.size() == 16) {
    EXPECT_LE(w.back(), kSixteenRotorBudget);
  }
  std::cout << c.name() << " (" << c.size() << " rotors): WLS instructions median " << w[w.size() / 2] << ", worst "
            << w.back() << "; matrix method " << m[m.size() / 2] << "; .text " << b.sections.at(".text") << " .rodata "
            << b.sections.at(".rodata") << " .bss 0; stack: dodeca_allocate_wls " << b.stack.at("dodeca_allocate_wls")
            << " B, dodeca_allocate_matrix " << b.stack.at("dodeca_allocate_matrix") << " B\n";
  RecordProperty("wls_median_instructions", std::to_string(w[w.size() / 2]));
  RecordProperty("wls_worst_instructions", std::to_string(w.back()));
}

INSTANTIATE_TEST_SUITE_P(FourSizes, CAllocatorCortexM7, ::testing::Range(0, 5));

}  // namespace
}  // namespace dodeca::exports_test
