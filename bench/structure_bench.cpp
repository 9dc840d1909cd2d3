// σ1 + σ2 (eqs. 28, 31) at scale: dodeca's sparse route (CHOLMOD supernodal factorisation on
// OpenBLAS, Lanczos for σ1, one right-hand side per member for σ2 in blocked multi-RHS solves on
// all cores) against the dense numpy/scipy baseline bench/dense_sigma_numpy.py (Cholesky of K plus
// a rigid-mode shift, OpenBLAS), in the same run, on the same matrices; the baseline's σ1, σ2 are
// checked equal to dodeca's. Sizes: 100 modules (a 5 × 5 × 4 block and a random connected
// vehicle), 1000 modules (10 × 10 × 10 block, σ2 exact over all 30 000 members), and with
// DODECA_BENCH_3000=1 a random 3000-module vehicle. The 1000-module block runs first so that its
// peak memory is measured alone (getrusage is a process-wide peak).
//
//   build/bench/structure_bench
//   DODECA_BENCH_CAP=120 build/bench/structure_bench   (cap of each baseline run, seconds)
//   DODECA_BENCH_3000=1 build/bench/structure_bench    (also 3000 modules, several minutes)
//   DODECA_BENCH_1000=0 build/bench/structure_bench    (skip 1000 modules: the 100-module rows only)

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unsupported/Eigen/SparseExtra>

#include "dodeca/config/configuration.hpp"
#include "dodeca/optimize/search.hpp"
#include "dodeca/structure/indicators.hpp"
#include "../tests/support/synthetic_vehicles.hpp"

namespace {

using namespace dodeca;
using namespace dodeca::structure;
using Clock = std::chrono::steady_clock;


/// A random connected vehicle of n modules (optimize::random_animal, seeded), rotors up.
Configuration random_vehicle(int n, unsigned long long seed) {
  std::vector<ModuleSpec> m;
  int k = 0;
  for (const auto& p : optimize::random_animal(n, seed)) m.push_back({p, 0, (k++ % 2 == 0) ? Spin::kCW : Spin::kCCW});
  return Configuration::create("random-" + std::to_string(n), m, ModuleParams{});
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

double cap_seconds() {
  const char* e = std::getenv("DODECA_BENCH_CAP");
  return e != nullptr ? std::atof(e) : 120.0;
}

struct Row {
  std::string name;
  int modules = 0, joints = 0, members = 0;
  double seconds = 0.0, cpu_seconds = 0.0, s_factor = 0.0, s_sigma1 = 0.0, s_sigma2 = 0.0;
  double sigma1 = 0.0, sigma2 = 0.0;
  long factor_nnz = 0;
  int solved = 0;
  bool certified = false;
  long rss_mib = 0;
  double np_seconds = -1.0, np_sigma1 = 0.0, np_sigma2 = 0.0;
  std::string np_blas;
};

/// Dense matrix in Matrix Market array format (column-major), for scipy.io.mmread.
void write_dense_market(const std::string& path, const MatrixX& M) {
  std::ofstream f(path);
  f << "%%MatrixMarket matrix array real general\n" << M.rows() << " " << M.cols() << "\n";
  f.precision(17);
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r) f << M(r, c) << "\n";
}

/// Runs bench/dense_sigma_numpy.py on the frame's K, axial rows and rigid modes.
void run_numpy(const FrameAnalysis& fa, Row& row) {
  const std::string dir = "/tmp/dodeca_bench_structure_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  Eigen::saveMarket(fa.stiffness(), dir + "/K.mtx");
  Eigen::saveMarket(fa.axial_rows(), dir + "/A.mtx");
  write_dense_market(dir + "/B.mtx", fa.rigid_modes());
  const std::string script = (std::filesystem::path(DODECA_BENCH_DIR) / "dense_sigma_numpy.py").string();
  const double cap = cap_seconds();
  const std::string cmd = "timeout " + std::to_string(static_cast<int>(std::ceil(cap)) + 30) + " /usr/bin/python3 " +
                          script + " " + dir + "/K.mtx " + dir + "/A.mtx " + dir + "/B.mtx --cap " +
                          std::to_string(cap) + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (pipe != nullptr && std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  if (pipe != nullptr) pclose(pipe);
  std::filesystem::remove_all(dir);
  try {
    const auto j = nlohmann::json::parse(out);
    row.np_blas = j.value("blas", "?");
    if (j.value("capped", false)) return;
    row.np_seconds = j["seconds"].get<double>();
    row.np_sigma1 = j["sigma1"].get<double>();
    row.np_sigma2 = j["sigma2"].get<double>();
  } catch (const std::exception&) {
    std::fprintf(stderr, "numpy baseline failed: %s\n", out.c_str());
  }
}

Row measure(const std::string& name, const Configuration& c, bool baseline) {
  Row row;
  row.name = name;
  row.modules = c.size();
  StructureOptions o;
  o.companions = false;
  int shown = -1;
  o.progress = [&](std::uint64_t d, std::uint64_t t) {
    const int pct = static_cast<int>(100.0 * static_cast<double>(d) / static_cast<double>(t));
    if (pct / 10 != shown / 10) std::fprintf(stderr, "%s: sigma2 %d%% of %llu members\n", name.c_str(), pct,
                                             static_cast<unsigned long long>(t));
    shown = pct;
  };
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  auto fa = make_frame_analysis(c, o);
  const StructureResult r = analyze(*fa, o);
  row.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  row.cpu_seconds = cpu_seconds() - c0;
  row.s_sigma1 = r.seconds_sigma1;
  row.s_sigma2 = r.seconds_sigma2;
  row.s_factor = row.seconds - r.seconds_sigma1 - r.seconds_sigma2;
  row.joints = r.joints;
  row.members = r.members;
  row.sigma1 = r.sigma1;
  row.sigma2 = r.sigma2;
  row.factor_nnz = r.factor_nonzeros;
  row.solved = r.sigma2_members_solved;
  row.certified = r.sigma2_certified && r.sigma2_method == "exact-all-members";
  row.rss_mib = peak_rss_kb() / 1024;
  if (baseline) run_numpy(*fa, row);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // accepts the common flags of scripts/run-benchmarks.sh
  std::vector<Row> rows;
  if (const char* e = std::getenv("DODECA_BENCH_1000"); e == nullptr || std::string(e) != "0")
    rows.push_back(measure("block 10x10x10", dodeca::testing::lattice_block(10, 10, 10), false));
  rows.push_back(measure("block 5x5x4", dodeca::testing::lattice_block(5, 5, 4), true));
  rows.push_back(measure("random (seed 1)", random_vehicle(100, 1), true));
  if (const char* e = std::getenv("DODECA_BENCH_3000"); e != nullptr && std::string(e) == "1")
    rows.push_back(measure("random (seed 1)", random_vehicle(3000, 1), false));
  std::printf("\nsigma1 + sigma2 (eqs. 28, 31), dodeca sparse vs numpy/scipy dense (%s), same run, same matrices\n",
              rows.back().np_blas.c_str());
  std::printf("%-16s %7s %7s %7s %10s %8s %8s %8s %8s %9s %11s %8s %10s %10s %9s\n", "vehicle", "modules", "joints",
              "members", "dodeca(s)", "cpu(s)", "asm+fac", "sigma1", "sigma2", "nnz(L)", "sigma2 over", "RSS MiB", "numpy(s)",
              "speed-up", "max rel.");
  for (const Row& r : rows) {
    const bool np = r.np_seconds > 0;
    const double diff = np ? std::max(std::abs(r.np_sigma1 - r.sigma1) / r.sigma1, std::abs(r.np_sigma2 - r.sigma2) / r.sigma2)
                           : 0.0;
    char over[32];
    std::snprintf(over, sizeof over, "%s%d", r.certified ? "all " : "", r.solved);
    char nps[32] = "-", ratio[32] = "-", rel[32] = "-";
    if (np) {
      std::snprintf(nps, sizeof nps, "%.3f", r.np_seconds);
      std::snprintf(ratio, sizeof ratio, "%.1fx", r.np_seconds / r.seconds);
      std::snprintf(rel, sizeof rel, "%.1e", diff);
    } else if (!r.np_blas.empty()) {
      std::snprintf(nps, sizeof nps, "> cap");
    }
    std::printf("%-16s %7d %7d %7d %10.3f %8.3f %8.3f %8.3f %8.3f %9ld %11s %8ld %10s %10s %9s\n", r.name.c_str(),
                r.modules, r.joints, r.members, r.seconds, r.cpu_seconds, r.s_factor, r.s_sigma1, r.s_sigma2, r.factor_nnz, over, r.rss_mib, nps,
                ratio, rel);
  }
  std::printf("(dodeca(s): frame assembly, factorisation, sigma1 and sigma2 of the library call, companions off; "
              "numpy(s): the dense computation after reading the matrices)\n");
  return 0;
}
