// Pictures of deformed frames (figs. 12 and 13): PNG and SVG files, and the extension check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "dodeca/config/builtins.hpp"
#include "dodeca/render/frame_render.hpp"
#include "dodeca/structure/indicators.hpp"

namespace dodeca::render {
namespace {

namespace fs = std::filesystem;
using namespace dodeca::structure;

struct Worst {
  std::unique_ptr<FrameAnalysis> fa;
  FrameFields fields;
};

/// The quadrotor's frame under its worst-case member load (sigma2 forces).
Worst quadrotor_worst() {
  Worst w;
  w.fa = make_frame_analysis(builtin("quadrotor"));
  const StructureResult r = analyze(*w.fa);
  const int nj = w.fa->num_joints();
  const MatrixX v = w.fa->displacements(w.fa->forces_to_load(r.sigma2_forces));
  w.fields.displacement = Eigen::Map<const MatrixX>(w.fa->translations(v).eval().data(), 3, nj);
  w.fields.axial_load = w.fa->axial_loads(v).col(0);
  w.fields.force = Eigen::Map<const MatrixX>(r.sigma2_forces.data(), 3, nj);
  return w;
}

TEST(FrameRender, WritesPngAndSvg) {
  const Worst w = quadrotor_worst();
  for (const char* ext : {".png", ".svg"}) {
    const fs::path path = fs::temp_directory_path() / (std::string("dodeca_structure_fig13") + ext);
    fs::remove(path);
    render_frame(path.string(), w.fa->frame(), w.fields, FrameRenderOptions{});
    ASSERT_TRUE(fs::exists(path));
    EXPECT_GT(fs::file_size(path), 1000u);
  }
  std::ifstream png(fs::temp_directory_path() / "dodeca_structure_fig13.png", std::ios::binary);
  char sig[4] = {};
  png.read(sig, 4);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  try {
    render_frame("/tmp/x.bmp", w.fa->frame(), w.fields);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "render: file '/tmp/x.bmp': extension must be .png or .svg, got '.bmp'");
  }
}

}  // namespace
}  // namespace dodeca::render
