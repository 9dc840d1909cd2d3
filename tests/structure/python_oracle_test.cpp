// Independent oracle: a NumPy implementation (own beam element, own local axes, own assembly,
// numpy.linalg.pinv by SVD) reads the Frame3DD export of configurations that are not in the repo
// and recomputes σ1 (eq. 28) and σ2 (eq. 31); they must match the sparse C++ route.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_command.hpp"

#include "dodeca/config/configuration.hpp"
#include "dodeca/structure/frame_export.hpp"

namespace dodeca::structure {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOracle = R"PY(
import sys, numpy as np
tok = []
lines = open(sys.argv[1]).read().splitlines()[1:]
for ln in lines:
    tok += [float(x) for x in ln.split('%')[0].split()]
k = 0
nn = int(tok[k]); k += 1
X = np.array(tok[k:k + 5 * nn]).reshape(nn, 5)[:, 1:4]; k += 5 * nn
nr = int(tok[k]); k += 1 + 7 * nr
ne = int(tok[k]); k += 1
E = np.array(tok[k:k + 13 * ne]).reshape(ne, 13); k += 13 * ne
n = 6 * nn
K = np.zeros((n, n)); Ax = np.zeros((ne, n))
for e in E:
    a, b = int(e[1]) - 1, int(e[2]) - 1
    A, J, Iy, Iz, Em, G = e[3], e[6], e[7], e[8], e[9], e[10]
    d = X[b] - X[a]; L = np.linalg.norm(d); x = d / L
    ref = np.eye(3)[np.argmin(np.abs(x))]          # another local-axis convention than dodeca's
    y = np.cross(x, ref); y /= np.linalg.norm(y); z = np.cross(x, y)
    R = np.vstack([x, y, z]); T = np.kron(np.eye(4), R)
    k_ = np.zeros((12, 12))
    def put(i, j, v): k_[i, j] = v; k_[j, i] = v
    put(0, 0, Em*A/L); put(6, 6, Em*A/L); put(0, 6, -Em*A/L)
    put(3, 3, G*J/L); put(9, 9, G*J/L); put(3, 9, -G*J/L)
    for (u1, r1, u2, r2, I, s) in ((1, 5, 7, 11, Iz, 1.0), (2, 4, 8, 10, Iy, -1.0)):
        c = Em * I
        put(u1, u1, 12*c/L**3); put(u2, u2, 12*c/L**3); put(u1, u2, -12*c/L**3)
        put(u1, r1, s*6*c/L**2); put(u1, r2, s*6*c/L**2); put(u2, r1, -s*6*c/L**2); put(u2, r2, -s*6*c/L**2)
        put(r1, r1, 4*c/L); put(r2, r2, 4*c/L); put(r1, r2, 2*c/L)
    Kg = T.T @ k_ @ T
    idx = list(range(6*a, 6*a+6)) + list(range(6*b, 6*b+6))
    K[np.ix_(idx, idx)] += Kg
    i = int(e[0]) - 1
    Ax[i, 6*a:6*a+3] = -Em*A/L * x; Ax[i, 6*b:6*b+3] = Em*A/L * x
Kp = np.linalg.pinv(K, rcond=1e-9, hermitian=True)
tr = [6*j + c for j in range(nn) for c in range(3)]
S = Kp[np.ix_(tr, tr)]
s1 = np.linalg.eigvalsh(0.5 * (S + S.T)).max()
s2 = np.linalg.norm(Ax @ Kp[:, tr], axis=1).max()
print(repr(s1), repr(s2), np.linalg.matrix_rank(K, tol=1e-9 * np.abs(K).max()))
)PY";

using testing::run;

Configuration unseen(const std::string& name, const std::vector<LatticePoint>& pts) {
  std::vector<ModuleSpec> m;
  for (std::size_t i = 0; i < pts.size(); ++i) m.push_back({pts[i], 0, i % 2 == 0 ? Spin::kCW : Spin::kCCW});
  return Configuration::create(name, m, ModuleParams{});
}

class NumpyOracle : public ::testing::TestWithParam<int> {};

TEST_P(NumpyOracle, SigmaOneAndTwoMatch) {
  const std::vector<Configuration> configs{unseen("trio-bent", {{0, 0, 0}, {1, -1, 0}, {1, 0, 1}}),
                                           unseen("tower-3", {{0, 0, 0}, {1, 1, 0}, {2, 1, 1}})};
  const Configuration& c = configs[static_cast<std::size_t>(GetParam())];
  auto fa = make_frame_analysis(c);
  const StructureResult r = analyze(*fa);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  const fs::path dir = fs::temp_directory_path();
  const fs::path f3 = dir / ("dodeca_oracle_" + c.name() + ".3dd"), py = dir / "dodeca_oracle.py";
  write_frame3dd(f3.string(), fa->frame(), fa->section(), VectorX(), 0, c.name());
  std::ofstream(py) << kOracle;
  std::istringstream out(run("/usr/bin/python3 " + py.string() + " " + f3.string()));
  double s1 = 0.0, s2 = 0.0;
  int rank = 0;
  out >> s1 >> s2 >> rank;
  EXPECT_EQ(rank, 6 * r.joints - 6);
  // Two independent implementations, SVD vs sparse Cholesky: agreement to 1e-6 relative (the
  // .3dd file carries 12 significant digits; cond(K) ~ 1e8).
  EXPECT_NEAR(s1, r.sigma1, 1e-6 * r.sigma1) << c.name();
  EXPECT_NEAR(s2, r.sigma2, 1e-6 * r.sigma2) << c.name();
}

INSTANTIATE_TEST_SUITE_P(Unseen, NumpyOracle, ::testing::Values(0, 1));

}  // namespace
}  // namespace dodeca::structure
