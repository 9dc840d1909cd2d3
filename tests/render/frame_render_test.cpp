// Pictures of deformed frames (figs. 12 and 13): PNG and SVG files, and the extension check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "dodeca/render/frame_render.hpp"
#include "../structure/worst_case_fields.hpp"

namespace dodeca::render {
namespace {

namespace fs = std::filesystem;
using structure::quadrotor_worst;
using structure::Worst;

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
