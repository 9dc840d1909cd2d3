// VTU and Frame3DD exports re-read independently; load cases.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_command.hpp"
#include "worst_case_fields.hpp"

#include "dodeca/config/builtins.hpp"
#include "dodeca/structure/frame_export.hpp"
#include "dodeca/structure/load_cases.hpp"

namespace dodeca::structure {
namespace {

namespace fs = std::filesystem;

using testing::run;

TEST(Vtu, ReReadByAnIndependentXmlReader) {
  const Worst w = quadrotor_worst();
  const fs::path path = fs::temp_directory_path() / "dodeca_structure_test.vtu";
  write_vtu(path.string(), w.fa->frame(), w.fields);
  // Python's xml.etree parses the file and reports counts and array summaries.
  const std::string script =
      "import sys, xml.etree.ElementTree as E\n"
      "r = E.parse(sys.argv[1]).getroot(); p = r.find('UnstructuredGrid/Piece')\n"
      "arr = {a.get('Name'): [float(x) for x in a.text.split()] for a in r.iter('DataArray')}\n"
      "d = arr['displacement']; ax = arr['axial_load']; c = arr['connectivity']\n"
      "print(p.get('NumberOfPoints'), p.get('NumberOfCells'), len(arr['Points']) // 3, len(c) // 2,\n"
      "      len(d) // 3, len(ax), repr(min(ax)), repr(max(abs(x) for x in d)), int(max(c)), set(arr['types']) == {3.0})\n";
  const fs::path py = fs::temp_directory_path() / "dodeca_read_vtu.py";
  std::ofstream(py) << script;
  std::istringstream out(run("/usr/bin/python3 " + py.string() + " " + path.string()));
  int np = 0, nc = 0, npts = 0, ncon = 0, nd = 0, nax = 0, cmax = 0;
  double ax_min = 0, dmax = 0;
  std::string types;
  out >> np >> nc >> npts >> ncon >> nd >> nax >> ax_min >> dmax >> cmax >> types;
  EXPECT_EQ(np, 72);
  EXPECT_EQ(nc, 120);
  EXPECT_EQ(npts, 72);
  EXPECT_EQ(ncon, 120);
  EXPECT_EQ(nd, 72);
  EXPECT_EQ(nax, 120);
  EXPECT_EQ(cmax, 71);
  EXPECT_EQ(types, "True");
  EXPECT_DOUBLE_EQ(ax_min, w.fields.axial_load.minCoeff());  // 17 digits round-trip
  EXPECT_DOUBLE_EQ(dmax, w.fields.displacement.cwiseAbs().maxCoeff());
}

TEST(Vtu, WrongFieldSizesAreRejected) {
  const Worst w = quadrotor_worst();
  FrameFields bad;
  bad.axial_load = VectorX::Zero(3);
  try {
    (void)vtu_string(w.fa->frame(), bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "fields.axial_load: expected size 120, got 3");
  }
}

TEST(Frame3dd, ReReadValuesAndCounts) {
  const Worst w = quadrotor_worst();
  const VectorX load = w.fa->forces_to_load(w.fields.force.reshaped()).col(0);
  const std::string text = frame3dd_string(w.fa->frame(), w.fa->section(), load, 3, "quadrotor");
  // Strip comments and read the numbers back.
  std::istringstream in(text);
  std::string line, title;
  std::getline(in, title);
  std::vector<double> tok;
  while (std::getline(in, line)) {
    std::istringstream ls(line.substr(0, line.find('%')));
    double x;
    while (ls >> x) tok.push_back(x);
  }
  std::size_t k = 0;
  ASSERT_EQ(static_cast<int>(tok[k++]), 72);  // nodes
  const Vector3 j5 = joint_m(w.fa->frame(), 5);
  EXPECT_NEAR(tok[k + 5 * 5 + 1], j5.x(), 1e-11);
  k += 72 * 5;
  ASSERT_EQ(static_cast<int>(tok[k++]), 1);  // reactions
  EXPECT_EQ(static_cast<int>(tok[k]), 4);    // fixed joint 3, 1-based
  k += 7;
  ASSERT_EQ(static_cast<int>(tok[k++]), 120);  // elements
  EXPECT_EQ(static_cast<int>(tok[k + 1]), w.fa->frame().members[0][0] + 1);
  EXPECT_NEAR(tok[k + 3], w.fa->section().area_m2, 1e-16);
  EXPECT_NEAR(tok[k + 9], 70e9, 1.0);
  k += 120 * 13;
  k += 5 + 1 + 3;  // flags, load-case count, gravity
  int loaded = static_cast<int>(tok[k++]);
  EXPECT_GT(loaded, 0);
  double fsum = 0.0;
  for (int i = 0; i < loaded; ++i) fsum += tok[k + 7 * i + 1] + tok[k + 7 * i + 2] + tok[k + 7 * i + 3];
  EXPECT_NEAR(fsum, load.reshaped(6, 72).topRows(3).sum(), 1e-9);
}

TEST(LoadCases, HoverIsBalancedWithoutRelief) {
  const Configuration c = builtin("quadrotor");
  auto fa = make_frame_analysis(c);
  const LoadCaseResult h = evaluate_load_case(c, *fa, LoadCase::kHover);
  // Exact hover: the thrust carries the weight, no rigid acceleration.
  EXPECT_LE(h.rigid_acceleration.norm(), 1e-9);
  EXPECT_NEAR(h.control_input.sum() * c.params().thrust_coefficient_n, 4 * c.params().mass_kg * kGravity, 1e-9);
  // Load balanced (eq. 22) and total vertical load zero.
  EXPECT_LE((fa->rigid_modes().transpose() * h.load).norm(), 1e-9);
  EXPECT_GT(h.max_compression_n + h.max_tension_n, 0.0);
  // A symmetric all-up quadrotor in hover: a uniform vertical field per module, small loads.
  EXPECT_GT(h.min_buckling_safety, 1.0);
  EXPECT_NEAR(h.euler_critical_load_n,
              M_PI * M_PI * 70e9 * fa->section().moment_y_m4 /
                  std::pow(fa->frame().member_length(0) * fa->frame().length_unit_m, 2),
              1e-9);
}

TEST(LoadCases, FullThrustNeedsInertiaReliefAndScalesLoads) {
  const Configuration c = builtin("tetra-quad");
  auto fa = make_frame_analysis(c);
  const LoadCaseResult h = evaluate_load_case(c, *fa, LoadCase::kHover);
  const LoadCaseResult f = evaluate_load_case(c, *fa, LoadCase::kFullThrust);
  // Upward acceleration a_z = (n k_th u_max·(mean η_z) − m g) / m, positive here.
  EXPECT_GT(f.rigid_acceleration(2), 1.0);
  EXPECT_LE((fa->rigid_modes().transpose() * f.load).norm(), 1e-9 * f.load.norm());
  EXPECT_GT(f.max_compression_n, h.max_compression_n);
  EXPECT_LT(f.min_buckling_safety, h.min_buckling_safety);
}

}  // namespace
}  // namespace dodeca::structure
