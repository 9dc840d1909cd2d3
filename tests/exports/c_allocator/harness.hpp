#pragma once
// What the tests and the benchmark of the generated C allocator (`dodeca export --format c`) share:
// the 1 kHz demand trajectory, the export of a case into a scratch folder, its builds (host gcc and
// the Cortex-M7 cross compiler), its runs (natively and under qemu-system-arm) and the library's
// answers to the same demands. Header-only and free of GoogleTest, so that bench/ can include it.
//
// Tools, from CMake (tests/CMakeLists.txt, bench/CMakeLists.txt): DODECA_HOST_CC, DODECA_ARM_CC,
// DODECA_ARM_SIZE, DODECA_ARM_NM, DODECA_QEMU_ARM; DODECA_SOURCE_DIR for the harness sources in
// tests/exports/c_allocator/.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dodeca/allocation/realtime.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/io/mjcf.hpp"
#include "dodeca/sim/allocator.hpp"

namespace dodeca::c_allocator_testing {

/// Control rate of the trajectory, Hz.
inline constexpr double kRateHz = 1000.0;
/// Envelope of the demand deviation as a fraction of each axis' reach (trajectory()): the first
/// kCalmFraction of the trajectory at kCalmAmplitude (mostly inside the attainable set), then a
/// ramp to kSaturatingAmplitude (well outside it: rotors saturate).
inline constexpr double kCalmFraction = 0.3;
inline constexpr double kCalmAmplitude = 0.25;
inline constexpr double kSaturatingAmplitude = 1.5;

/// Path of a harness source file in the repository.
inline std::string source(const std::string& name) {
  return std::string(DODECA_SOURCE_DIR) + "/tests/exports/c_allocator/" + name;
}

/// Runs a shell command; returns its exit status, `out` gets its stdout and stderr.
inline int run(const std::string& cmd, std::string* out = nullptr) {
  char name[] = "/tmp/dodeca_c_allocator_cmd_XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  ::close(fd);
  const int st = std::system((cmd + " > " + name + " 2>&1").c_str());
  std::ifstream f(name);
  std::stringstream ss;
  ss << f.rdbuf();
  if (out) *out = ss.str();
  std::filesystem::remove(name);
  return st;
}

/// A scratch folder, removed with its content when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    std::string t = "/tmp/dodeca_c_allocator_" + tag + "_XXXXXX";
    std::vector<char> buf(t.begin(), t.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
    path_ = buf.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::string operator/(const std::string& f) const { return (path_ / f).string(); }

 private:
  std::filesystem::path path_;
};

/// A configuration with everything the library's allocators need, and its C export.
struct Case {
  Configuration config;
  ActuationMatrix M;
  AllocationMatrix C;  ///< the export's allocation matrix (pinv unless said otherwise)
  VectorX u_h;         ///< the export's hover input
  Wrench t_h = Wrench::Zero();
  double u_min = 0.0, u_max = 1.0;
  api::ExportReport report;
};

inline Case make_case(const Configuration& c, const std::string& precision = "float") {
  Case k{c, actuation_matrix(c), {}, io::export_hover_input(c), hover_wrench(c), c.params().u_min, c.params().u_max, {}};
  k.C = dynamics::pseudo_inverse(k.M);
  k.report = api::export_config(c, {"c", "pinv", precision});
  return k;
}

/// Reach of each axis: what the rotors give from mid-range to full range in that axis alone,
/// ½ (u_max − u_min) Σ_i |M_ki|. Axes the vehicle cannot actuate (f_x, f_y of a 4DOF vehicle) get
/// the mean reach of the force axes, so their (ignored) demands are not zero.
inline Wrench axis_reach(const Case& k) {
  Wrench r;
  for (int a = 0; a < 6; ++a) r(a) = 0.5 * (k.u_max - k.u_min) * k.M.row(a).cwiseAbs().sum();
  const double force = r.head<3>().mean();
  for (int a = 0; a < 6; ++a)
    if (!(r(a) > 0.0)) r(a) = force;
  return r;
}

/// `count` demands of a smooth 1 kHz trajectory around hover: on every axis a sum of two sines
/// (0.2–2.6 Hz, seeded phases) scaled to the axis' reach by an envelope that is calm for
/// kCalmFraction of the way and then ramps to kSaturatingAmplitude; each demand rounded to float
/// (the values the float build receives), the library gets the same numbers.
inline std::vector<Wrench> trajectory(const Case& k, int count, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI), freq(0.2, 2.6);
  double f1[6], f2[6], p1[6], p2[6];
  for (int a = 0; a < 6; ++a) {
    f1[a] = freq(rng);
    f2[a] = freq(rng);
    p1[a] = phase(rng);
    p2[a] = phase(rng);
  }
  const Wrench reach = axis_reach(k);
  std::vector<Wrench> out(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    const double s = j / kRateHz;
    const double ramp = std::clamp((static_cast<double>(j) / count - kCalmFraction) / (1.0 - kCalmFraction), 0.0, 1.0);
    const double amp = kCalmAmplitude + (kSaturatingAmplitude - kCalmAmplitude) * ramp;
    Wrench t;
    for (int a = 0; a < 6; ++a)
      t(a) = k.t_h(a) + amp * reach(a) / std::sqrt(6.0) *
                            (std::sin(2.0 * M_PI * f1[a] * s + p1[a]) + 0.5 * std::sin(2.0 * M_PI * f2[a] * s + p2[a]));
    for (int a = 0; a < 6; ++a) t(a) = static_cast<double>(static_cast<float>(t(a)));
    out[static_cast<std::size_t>(j)] = t;
  }
  return out;
}

/// The answers of one allocator run over a trajectory, one row per demand.
struct Answers {
  std::vector<VectorX> wls;                 ///< WLS u
  std::vector<std::vector<int>> working_set;  ///< −1 / 0 / +1 per rotor
  std::vector<int> result;                  ///< iterations (or the C code's negative result)
  std::vector<VectorX> matrix;              ///< the matrix method's u
};

/// The library's WlsAllocator (default options, as the export) and sim::MatrixAllocator.
inline Answers library_answers(const Case& k, const std::vector<Wrench>& demands) {
  allocation::WlsAllocator wls(k.M, k.u_h, k.u_min, k.u_max);
  sim::MatrixAllocator mat(k.C, k.u_h, k.t_h, k.u_min, k.u_max);
  Answers a;
  VectorX u(k.M.cols()), um(k.M.cols());
  for (const Wrench& t : demands) {
    a.result.push_back(wls.allocate(t, u));
    a.wls.push_back(u);
    a.working_set.push_back(wls.working_set());
    mat.allocate(t, um);
    a.matrix.push_back(um);
  }
  return a;
}

/// Writes the export into `dir` (as `dodeca export --format c -o DIR` does).
inline void write_case(const Case& k, const std::filesystem::path& dir) { api::write_export(k.report, dir.string()); }

/// The demands as the harnesses read them: 6 reals each, float or double, native byte order.
inline std::string demand_bytes(const std::vector<Wrench>& demands, bool double_precision) {
  std::string s;
  for (const Wrench& t : demands)
    for (int a = 0; a < 6; ++a) {
      if (double_precision) {
        const double v = t(a);
        s.append(reinterpret_cast<const char*>(&v), sizeof v);
      } else {
        const float v = static_cast<float>(t(a));
        s.append(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
  return s;
}

/// Flags the host build of the generated code must pass (C99, pedantic, warnings as errors, and no
/// double arithmetic sneaking into the float build).
inline const char* kHostFlags = "-std=c99 -Wall -Wextra -Werror -pedantic -Wdouble-promotion -Wshadow -O2";

/// Compiles dir/dodeca_allocator.c with the host compiler into dir/dodeca_allocator.o and links the
/// host harness as dir/host_harness. Returns "" or the compiler's complaint.
inline std::string build_host(const std::filesystem::path& dir) {
  std::string out;
  const std::string d = dir.string();
  if (run(std::string(DODECA_HOST_CC) + " " + kHostFlags + " -c " + d + "/dodeca_allocator.c -o " + d +
              "/dodeca_allocator.o",
          &out) != 0)
    return "compiling dodeca_allocator.c: " + out;
  if (run(std::string(DODECA_HOST_CC) + " " + kHostFlags + " -I" + d + " " + source("host_harness.c") + " " + d +
              "/dodeca_allocator.o -lm -o " + d + "/host_harness",
          &out) != 0)
    return "building the host harness: " + out;
  return "";
}

/// Reads the harnesses' output (host_harness.c's layout) for `count` demands of `n` rotors.
inline Answers read_answers(const std::string& bytes, int count, int n, bool double_precision) {
  const std::size_t real = double_precision ? sizeof(double) : sizeof(float);
  const std::size_t row = 2 * n * real + n + sizeof(std::int32_t);
  if (bytes.size() != row * static_cast<std::size_t>(count))
    throw std::runtime_error("harness output: expected " + std::to_string(row * count) + " bytes, got " +
                             std::to_string(bytes.size()));
  Answers a;
  const char* p = bytes.data();
  auto reals = [&](VectorX& v) {
    v.resize(n);
    for (int i = 0; i < n; ++i, p += real) {
      if (double_precision) {
        double x;
        std::memcpy(&x, p, sizeof x);
        v(i) = x;
      } else {
        float x;
        std::memcpy(&x, p, sizeof x);
        v(i) = x;
      }
    }
  };
  for (int j = 0; j < count; ++j) {
    VectorX u, um;
    reals(u);
    std::vector<int> ws(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) ws[static_cast<std::size_t>(i)] = static_cast<signed char>(*p++);
    std::int32_t r;
    std::memcpy(&r, p, sizeof r);
    p += sizeof r;
    reals(um);
    a.wls.push_back(u);
    a.working_set.push_back(ws);
    a.result.push_back(r);
    a.matrix.push_back(um);
  }
  return a;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// Runs dir/host_harness on the demands. @throws std::runtime_error if it fails.
inline Answers run_host(const std::filesystem::path& dir, const std::vector<Wrench>& demands, int n,
                        bool double_precision) {
  const std::string d = dir.string();
  write_file(d + "/demands.bin", demand_bytes(demands, double_precision));
  std::string out;
  if (run(d + "/host_harness " + d + "/demands.bin " + d + "/answers.bin", &out) != 0)
    throw std::runtime_error("host harness failed: " + out);
  return read_answers(read_file(d + "/answers.bin"), static_cast<int>(demands.size()), n, double_precision);
}

/// Largest |a − b| over every demand and rotor.
inline double max_difference(const std::vector<VectorX>& a, const std::vector<VectorX>& b) {
  double m = 0.0;
  for (std::size_t j = 0; j < a.size() && j < b.size(); ++j) m = std::max(m, (a[j] - b[j]).cwiseAbs().maxCoeff());
  return m;
}

/// Flags of the Cortex-M7 build (the Pixhawk 4's STM32F765: single-precision FPU).
inline const char* kCortexM7Flags = "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard -O2 -Werror";

/// What the Cortex-M7 build of the allocator is made of.
struct ArmBuild {
  std::string error;                       ///< "" or what failed
  std::map<std::string, long> sections;    ///< .text, .rodata, .data, .bss of dodeca_allocator.o (bytes)
  std::map<std::string, long> stack;       ///< per function (-fstack-usage), bytes
  std::vector<std::string> undefined;      ///< the allocator object's undefined symbols (nm -u)
  std::string elf;
};

/// The recorded trajectory as the Cortex-M7 harness includes it (trajectory.h).
inline std::string trajectory_header(const std::vector<Wrench>& demands, const std::string& answers_path) {
  std::ostringstream s;
  s << "/* generated by the test: the demands as float bit patterns */\n#define DODECA_DEMANDS " << demands.size()
    << "\nstatic const char dodeca_answers_path[] = \"" << answers_path << "\";\n"
    << "static const uint32_t dodeca_demand_bits[] = {\n";
  for (const Wrench& t : demands) {
    for (int a = 0; a < 6; ++a) {
      const float v = static_cast<float>(t(a));
      std::uint32_t b;
      std::memcpy(&b, &v, sizeof b);
      char buf[16];
      std::snprintf(buf, sizeof buf, "0x%08xu,", b);
      s << buf;
    }
    s << "\n";
  }
  s << "};\n";
  return s.str();
}

/// Cross-compiles dir/dodeca_allocator.c (-mcpu=cortex-m7 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard
/// -O2, C99 pedantic, -fstack-usage) and links the Cortex-M7 harness with the recorded `demands` into
/// dir/arm_harness.elf.
inline ArmBuild build_arm(const std::filesystem::path& dir, const std::vector<Wrench>& demands) {
  ArmBuild b;
  const std::string d = dir.string(), cm = source("cortex_m");
  const std::string cc = std::string(DODECA_ARM_CC) + " " + kCortexM7Flags;
  const std::string harness = " -std=gnu99 -Wall -Wextra -I" + cm + " -I" + d;
  write_file(d + "/trajectory.h", trajectory_header(demands, d + "/arm_answers.bin"));
  std::string out;
  if (run("cd " + d + " && " + cc + " -std=c99 -Wall -Wextra -pedantic -fstack-usage -c dodeca_allocator.c -o arm_allocator.o",
          &out) != 0)
    return b.error = "arm-none-eabi-gcc dodeca_allocator.c: " + out, b;
  if (run(cc + harness + " -c " + cm + "/arm_harness.c -o " + d + "/arm_harness.o", &out) != 0 ||
      run(cc + harness + " -c " + cm + "/startup.c -o " + d + "/startup.o", &out) != 0)
    return b.error = "arm-none-eabi-gcc harness: " + out, b;
  b.elf = d + "/arm_harness.elf";
  if (run(cc + " -nostartfiles -T " + cm + "/link.ld --specs=nano.specs --specs=nosys.specs " + d + "/startup.o " + d +
              "/arm_harness.o " + d + "/arm_allocator.o -lm -o " + b.elf,
          &out) != 0)
    return b.error = "linking the Cortex-M7 image: " + out, b;
  if (run(std::string(DODECA_ARM_SIZE) + " -A " + d + "/arm_allocator.o", &out) != 0) return b.error = out, b;
  const std::regex section(R"(^(\.\w+)\s+(\d+)\s+\d+\s*$)");
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_match(line, m, section)) b.sections[m[1]] = std::stol(m[2]);
  }
  const std::regex su(R"(^\S+:\d+:\d+:(\w+)\s+(\d+)\s+\S+\s*$)");
  std::istringstream sus(read_file(d + "/arm_allocator.su"));
  for (std::string line; std::getline(sus, line);) {
    std::smatch m;
    if (std::regex_match(line, m, su)) b.stack[m[1]] = std::stol(m[2]);
  }
  if (run(std::string(DODECA_ARM_NM) + " -u " + d + "/arm_allocator.o", &out) != 0) return b.error = out, b;
  std::istringstream syms(out);
  for (std::string w; syms >> w;)
    if (w != "U") b.undefined.push_back(w);
  return b;
}

/// Builds the instruction-counting plugin into `dir`; returns its path. @throws std::runtime_error.
inline std::string build_count_plugin(const std::filesystem::path& dir) {
  const std::string so = (dir / "libcount_plugin.so").string();
  std::string out;
  if (run(std::string(DODECA_HOST_CC) + " -shared -fPIC -O2 -Wall -Wextra -Werror " + source("count_plugin.c") + " -o " +
              so,
          &out) != 0)
    throw std::runtime_error("building the QEMU plugin: " + out);
  return so;
}

/// What a run of the Cortex-M7 image under qemu-system-arm gave.
struct ArmRun {
  std::string answers;              ///< the bytes written through semihosting (host_harness.c's layout)
  std::vector<long> wls_instructions;     ///< per demand, instructions of dodeca_allocate_wls
  std::vector<long> matrix_instructions;  ///< per demand, of dodeca_allocate_matrix
  long mark_overhead = 0;           ///< instructions of one empty mark pair, subtracted from the above
};

/// Seconds the Cortex-M7 run may take before it counts as hung.
inline constexpr int kQemuTimeoutSeconds = 120;

/// Runs the image on the MPS2 AN500 model (Cortex-M7) with semihosting and the counting plugin.
/// @throws std::runtime_error if it fails.
inline ArmRun run_arm(const ArmBuild& b, const std::string& plugin, std::size_t demands) {
  const std::filesystem::path dir = std::filesystem::path(b.elf).parent_path();
  std::string out;
  if (run(std::string(DODECA_ARM_NM) + " " + b.elf, &out) != 0) throw std::runtime_error("nm: " + out);
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(([0-9a-f]+) T dodeca_count_mark)")))
    throw std::runtime_error("no dodeca_count_mark in the image");
  const unsigned long mark = std::stoul(m[1], nullptr, 16) & ~1UL;  // Thumb: the address without bit 0
  const std::string counts = (dir / "counts.txt").string();
  char mark_hex[32];
  std::snprintf(mark_hex, sizeof mark_hex, "0x%lx", mark);
  const std::string cmd = "timeout " + std::to_string(kQemuTimeoutSeconds) + " " + DODECA_QEMU_ARM +
                          " -M mps2-an500 -nographic -monitor none -serial none"
                          " -semihosting-config enable=on,target=native -kernel " + b.elf +
                          " -plugin file=" + plugin + ",mark=" + mark_hex + ",out=" + counts;
  if (run(cmd, &out) != 0) throw std::runtime_error("qemu-system-arm failed: " + cmd + "\n" + out);
  ArmRun r;
  r.answers = read_file((dir / "arm_answers.bin").string());
  std::vector<long> d;
  std::istringstream in(read_file(counts));
  for (long x; in >> x;) d.push_back(x);
  // Marks: two back to back, then per demand before the WLS, after it, after the matrix method.
  if (d.size() != 2 + 3 * demands - 1)
    throw std::runtime_error("expected " + std::to_string(2 + 3 * demands - 1) + " mark intervals, got " +
                             std::to_string(d.size()));
  r.mark_overhead = d[0];
  for (std::size_t j = 0; j < demands; ++j) {
    r.wls_instructions.push_back(d[2 + 3 * j] - r.mark_overhead);
    r.matrix_instructions.push_back(d[3 + 3 * j] - r.mark_overhead);
  }
  return r;
}

}  // namespace dodeca::c_allocator_testing
