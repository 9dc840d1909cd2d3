#include "dodeca/config/builtins.hpp"

#include <functional>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/status.hpp"

namespace dodeca {
namespace {

using geometry::operator+;

constexpr Spin CW = Spin::kCW;
constexpr Spin CCW = Spin::kCCW;

LatticePoint times(const LatticePoint& q, int k) { return {k * q[0], k * q[1], k * q[2]}; }

// In-layer directions (layer 0): a along +x... (1,-1,0) is along +x in the body frame.
constexpr LatticePoint kA{1, -1, 0};
constexpr LatticePoint kB{1, 0, -1};
// Downward neighbours of the origin, at azimuths 270°, 30°, 150° (docs/notation.md, lattice).
constexpr LatticePoint kD270{-1, -1, 0};
constexpr LatticePoint kD30{0, -1, -1};
constexpr LatticePoint kD150{-1, 0, -1};
// The six in-layer neighbours of the origin by azimuth -120°, -60°, 0°, 60°, 120°, 180°.
constexpr std::array<LatticePoint, 6> kRing{{{-1, 0, 1}, {0, -1, 1}, {1, -1, 0}, {1, 0, -1}, {0, 1, -1}, {-1, 1, 0}}};

std::vector<ModuleSpec> all_up(const std::vector<LatticePoint>& pts, const std::vector<Spin>& spins) {
  std::vector<ModuleSpec> m;
  for (std::size_t i = 0; i < pts.size(); ++i) m.push_back({pts[i], 0, spins[i]});
  return m;
}

std::vector<ModuleSpec> quadrotor() {
  // 2 × 2 rhombus; diagonal pairs share a spin so yaw comes from drag torque.
  return all_up({{0, 0, 0}, kA, kB, kA + kB}, {CW, CCW, CCW, CW});
}

std::vector<ModuleSpec> hexarotor() {
  std::vector<LatticePoint> p(kRing.begin(), kRing.end());
  return all_up(p, {CW, CCW, CW, CCW, CW, CCW});
}

std::vector<ModuleSpec> hexarotor_6dof() {
  // Alternating 70.53° / 41.81° tilts with 3-fold symmetry (rotor indices of H): rank 6 with a
  // minimum-norm hover input of 0.58 on average, Table II's value for the 6DOF hexarotor.
  const std::array<int, 6> rotors{1, 10, 4, 9, 2, 8};
  auto m = hexarotor();
  for (std::size_t i = 0; i < 6; ++i) m[i].rotor = rotors[i];
  return m;
}

std::vector<ModuleSpec> tetra_quad() {
  // Top module first: the rows of eq. (45) in this order with spins (CW, CCW, CW, CCW).
  return all_up({{0, 0, 0}, kD270, kD30, kD150}, {CW, CCW, CW, CCW});
}

std::vector<ModuleSpec> tetra_deca() {
  const std::vector<LatticePoint> p{{0, 0, 0},          kD270,         kD30,          kD150,
                                    times(kD270, 2),    times(kD30, 2), times(kD150, 2), kD270 + kD30,
                                    kD30 + kD150,       kD270 + kD150};
  return all_up(p, {CW, CCW, CW, CCW, CW, CCW, CW, CCW, CW, CCW});
}

std::vector<ModuleSpec> tetra_hexadeca() {
  // Four tetra-quads at the corners of a tetrahedron of twice the size; alternate quads mirror spins.
  const auto tq = tetra_quad();
  const std::array<LatticePoint, 4> corners{{{0, 0, 0}, times(kD270, 2), times(kD30, 2), times(kD150, 2)}};
  const std::array<bool, 4> flip{false, true, false, true};
  std::vector<ModuleSpec> m;
  for (std::size_t c = 0; c < 4; ++c)
    for (const auto& s : tq) {
      const Spin sp = flip[c] ? (s.spin == CW ? CCW : CW) : s.spin;
      m.push_back({s.lattice + corners[c], 0, sp});
    }
  return m;
}

std::vector<ModuleSpec> array_4x4() {
  std::vector<LatticePoint> p;
  std::vector<Spin> s;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      p.push_back(times(kA, i) + times(kB, j));
      s.push_back((i + j) % 2 == 0 ? CW : CCW);
    }
  return all_up(p, s);
}

std::vector<ModuleSpec> omni_12() {
  // Program V.1 (Section V.G): the best 12-module 6DOF configuration found for the largest
  // torque ball around hover (Program III.3 with Q = S_torque, u^h = M_tt⁺ t^h) under the wake
  // exclusion of eq. (38): 67.9914 N m, by the anytime search `dodeca optimize --modules 12
  // --dof 6 --objective torque --time-limit 40` (and `--seed 7 --iterations 200000 --rounds 2`,
  // reproducibly); the previous one (67.982 N m, `--seed 4`) with one spin flipped (module at
  // (-1, 5, -4) to CCW). Optimality not proven (bench/README.md). Two layers, a long bent arm of
  // tilted rotors whose tangential thrust at long radii gives yaw, and vertical rotors for roll
  // and pitch. Same as examples/omni-12-optimized.json.
  return {
      {{0, 0, 0}, 0, CCW},   {{0, 1, -1}, 8, CCW},  {{-3, 3, 0}, 2, CCW},   {{-2, 4, -2}, 4, CCW},
      {{-4, 4, 2}, 2, CW},   {{-4, 3, 1}, 9, CW},   {{-2, 5, -3}, 10, CW},  {{-1, 5, -4}, 15, CCW},
      {{-1, 6, -5}, 10, CCW}, {{-5, 4, 3}, 0, CCW}, {{-2, 3, -1}, 0, CCW},  {{-1, 2, -1}, 1, CW},
  };
}

std::vector<ModuleSpec> omni_6() {
  // Program V.1 at six modules: the proven optimum of the largest torque ball around hover
  // (Program III.3 with Q = S_torque; at n = rank = 6 the hover input is unique) under the wake
  // exclusion of eq. (38), over every 6-module lattice animal and every upward rotor and spin:
  // 15.240149 N m, proven by `dodeca optimize --modules 6 --dof 6 --method certify` (status
  // optimal, gap 5.4e-7; bench/README.md). A vertical rotor at the tip of the bottom layer, two
  // 41.8° and three 70.5° rotors, five of six CW: yaw from tangential thrust, not drag.
  return {
      {{0, 0, 0}, 0, CW},  {{-1, 3, -2}, 10, CW}, {{-2, 2, 2}, 9, CW},
      {{-1, 1, 0}, 1, CW}, {{-1, 2, 1}, 2, CW},   {{-1, 2, -1}, 4, CCW},
  };
}

struct Builtin {
  BuiltinInfo info;
  std::function<std::vector<ModuleSpec>()> make;
};

const std::vector<Builtin>& table() {
  static const std::vector<Builtin> t{
      {{"quadrotor", "2x2 rhombus in one layer (Tables I and II)"}, quadrotor},
      {{"hexarotor", "ring of 6 around an empty site, one layer"}, hexarotor},
      {{"hexarotor-6dof", "the hexarotor ring with alternating 70.5/41.8 deg tilted rotors: 6DOF"}, hexarotor_6dof},
      {{"tetra-quad", "3 + 1 tetrahedron, 2 layers (eq. 45)"}, tetra_quad},
      {{"tetra-deca", "6 + 3 + 1 tetrahedron, 3 layers"}, tetra_deca},
      {{"tetra-hexadeca", "four tetra-quads at the corners of a double-size tetrahedron, 4 layers"}, tetra_hexadeca},
      {{"array-4x4", "4x4 rhombus in one layer"}, array_4x4},
      {{"omni-12", "6DOF 12-module, 2 layers: the best Program V.1 configuration found (largest torque ball, wake-free)"},
       omni_12},
      {{"omni-6", "6DOF 6-module, 2 layers: the proven Program V.1 optimum (largest torque ball, wake-free)"}, omni_6},
  };
  return t;
}

}  // namespace

const std::vector<BuiltinInfo>& builtin_list() {
  static const std::vector<BuiltinInfo> l = [] {
    std::vector<BuiltinInfo> v;
    for (const auto& b : table()) v.push_back(b.info);
    return v;
  }();
  return l;
}

bool is_builtin(const std::string& name) {
  for (const auto& b : table())
    if (b.info.name == name) return true;
  return false;
}

Configuration builtin(const std::string& name, const ModuleParams& params) {
  for (const auto& b : table())
    if (b.info.name == name) return Configuration::create(name, b.make(), params);
  std::string known;
  for (const auto& b : table()) known += (known.empty() ? "" : ", ") + b.info.name;
  throw InputError("configuration: unknown built-in '" + name + "' (built-ins: " + known + ")");
}

}  // namespace dodeca
