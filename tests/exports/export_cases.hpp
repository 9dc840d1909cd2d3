#pragma once
// What the consumer tests of the exports compare with: the model of each case (every built-in and
// the 20 random configurations of random_vehicles.hpp), the mass properties of rigid parts added
// up, and M_tt rebuilt from rotor geometry as Fact II.6 states it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/random_vehicles.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"

namespace dodeca::exports_test {

/// Relative agreement of what a consumer rebuilds from an export written with 12 significant
/// digits (io's XML exports) with the model.
inline constexpr double kRebuilt = 1e-9;

inline std::vector<Configuration> all_cases() {
  std::vector<Configuration> out;
  for (const BuiltinInfo& b : builtin_list()) out.push_back(builtin(b.name));
  for (Configuration& c : testing::random_test_configurations()) out.push_back(std::move(c));
  return out;
}

/// ‖a − b‖ / max(‖b‖, tiny): matrices and vectors.
template <class A, class B>
double rel(const A& a, const B& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

/// A rigid part as a consumer reports it: mass, centre of mass and inertia about it (body axes).
struct Part {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 inertia = Matrix3::Zero();
};

/// Mass, centre of mass and inertia about the centre of mass of the parts together (eq. 4's
/// parallel-axis sum).
inline Part combine(const std::vector<Part>& parts) {
  Part t;
  for (const Part& p : parts) {
    t.mass += p.mass;
    t.com += p.mass * p.com;
  }
  t.com /= t.mass;
  for (const Part& p : parts) {
    const Vector3 r = p.com - t.com;
    t.inertia += p.inertia + p.mass * (r.squaredNorm() * Matrix3::Identity() - r * r.transpose());
  }
  return t;
}

/// M_tt of rotors at positions p_i with directions η_i and spins ε_i (Fact II.6).
inline ActuationMatrix actuation_from_rotors(const std::vector<Vector3>& p, const std::vector<Vector3>& eta,
                                             const std::vector<double>& spin, double k_th, double k_to) {
  ActuationMatrix M(6, static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    M.col(static_cast<Eigen::Index>(i)).head<3>() = k_th * eta[i];
    M.col(static_cast<Eigen::Index>(i)).tail<3>() = k_to * spin[i] * eta[i] + k_th * p[i].cross(eta[i]);
  }
  return M;
}

/// A file in the system's temporary folder, removed when the object goes.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() / ("dodeca_exports_" + std::to_string(::getpid()) + "_" + name)) {
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

/// Runs a shell command; returns its exit status and fills `out` with stdout and stderr.
inline int run(const std::string& cmd, std::string* out) {
  const TempFile log("cmd.log", "");
  const int st = std::system((cmd + " > " + log.path() + " 2>&1").c_str());
  std::ifstream f(log.path());
  std::stringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  return st;
}

}  // namespace dodeca::exports_test
