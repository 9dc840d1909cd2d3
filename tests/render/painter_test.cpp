// The painter's algorithm and the viewport (painter.hpp).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "dodeca/render/painter.hpp"

namespace dodeca::render {
namespace {

constexpr double kTight = 1e-12;

/// A canvas that records the order and pixel coordinates of what it is asked to draw.
class RecordingCanvas final : public Canvas {
 public:
  std::vector<std::string> log;
  std::vector<Vector2> points;
  void line(const Vector2& a, const Vector2& b, const Stroke&) override {
    log.push_back("line");
    points.push_back(a);
    points.push_back(b);
  }
  void polygon(const std::vector<Vector2>& p, const std::optional<Rgba>&, const std::optional<Stroke>&) override {
    log.push_back("polygon" + std::to_string(p.size()));
    points.insert(points.end(), p.begin(), p.end());
  }
  void hatch(const std::vector<Vector2>&, const std::vector<Vector2>&, const HatchStyle&) override {
    log.push_back("hatch");
  }
  void text(const Vector2& at, const std::string& s, const TextStyle&) override {
    log.push_back("text:" + s);
    points.push_back(at);
  }
  double text_width(const std::string& s, const TextStyle& st) override { return 0.5 * st.size_px * s.size(); }
};

TEST(Painter, PaintsFarToNearAndKeepsInsertionOrderForEqualDepth) {
  Painter P;
  P.text(2.0, {0, 0}, "near", TextStyle{});
  P.text(-1.0, {0, 0}, "far", TextStyle{});
  P.text(0.5, {0, 0}, "mid-a", TextStyle{});
  P.text(0.5, {0, 0}, "mid-b", TextStyle{});
  RecordingCanvas cv;
  P.paint(cv, Viewport{});
  EXPECT_EQ(cv.log, (std::vector<std::string>{"text:far", "text:mid-a", "text:mid-b", "text:near"}));
}

TEST(Painter, ViewportFlipsYAndScales) {
  const Viewport vp{10.0, Vector2(100.0, 50.0)};
  EXPECT_LT((vp.to_px({0.0, 0.0}) - Vector2(100.0, 50.0)).norm(), kTight);
  EXPECT_LT((vp.to_px({1.0, 2.0}) - Vector2(110.0, 30.0)).norm(), kTight);  // screen up = pixel rows up
}

TEST(Painter, BoundsCoverEveryPoint) {
  Painter P;
  P.line(0.0, {-1.0, 2.0}, {3.0, -4.0}, Stroke{});
  P.polygon(0.0, {{5.0, 0.0}, {6.0, 1.0}, {5.0, 1.0}}, Rgba{}, std::nullopt);
  const Bounds b = P.bounds();
  EXPECT_FALSE(b.empty);
  EXPECT_DOUBLE_EQ(b.min.x(), -1.0);
  EXPECT_DOUBLE_EQ(b.min.y(), -4.0);
  EXPECT_DOUBLE_EQ(b.max.x(), 6.0);
  EXPECT_DOUBLE_EQ(b.max.y(), 2.0);
  EXPECT_DOUBLE_EQ(b.width(), 7.0);
  EXPECT_TRUE(Painter{}.bounds().empty);
}

TEST(Painter, ArrowEndsAtItsTipWithASymmetricHead) {
  Painter P;
  P.arrow(0.0, {0.0, 0.0}, {2.0, 0.0}, Stroke{}, 0.5);
  RecordingCanvas cv;
  P.paint(cv, Viewport{});
  ASSERT_EQ(cv.log, (std::vector<std::string>{"line", "polygon3"}));
  // Shaft stops at the head's base; the head's first vertex is the tip, the others mirror in the axis.
  EXPECT_LT((cv.points[1] - Vector2(1.5, 0.0)).norm(), kTight);
  EXPECT_LT((cv.points[2] - Vector2(2.0, 0.0)).norm(), kTight);
  EXPECT_NEAR(cv.points[3].x(), 1.5, kTight);
  EXPECT_NEAR(cv.points[3].y(), -cv.points[4].y(), kTight);
  // A zero-length arrow (seen end-on) draws nothing.
  Painter Q;
  Q.arrow(0.0, {1.0, 1.0}, {1.0, 1.0}, Stroke{}, 0.5);
  EXPECT_EQ(Q.size(), 0u);
}

TEST(Rgba, HexAndLighter) {
  const Rgba c = Rgba::hex(0xFF8000);
  EXPECT_DOUBLE_EQ(c.r, 1.0);
  EXPECT_NEAR(c.g, 128.0 / 255.0, kTight);
  EXPECT_DOUBLE_EQ(c.b, 0.0);
  const Rgba w = c.lighter(1.0);
  EXPECT_DOUBLE_EQ(w.g, 1.0);
  EXPECT_DOUBLE_EQ(w.b, 1.0);
}

}  // namespace
}  // namespace dodeca::render
