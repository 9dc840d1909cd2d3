#pragma once
// A PNG read back through cairo, for tests that look at written pictures pixel by pixel.

#include <cairo.h>

#include <cstdint>
#include <string>

#include "dodeca/types.hpp"

namespace dodeca::test_support {

class Png {
 public:
  explicit Png(const std::string& path) : s_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Png() { cairo_surface_destroy(s_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  [[nodiscard]] bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(s_); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(s_); }
  /// RGB in [0, 1] of pixel (x, y) (the pictures are opaque, so premultiplication is moot).
  [[nodiscard]] Vector3 rgb(int x, int y) const {
    cairo_surface_flush(s_);
    const unsigned char* row = cairo_image_surface_get_data(s_) + y * cairo_image_surface_get_stride(s_);
    const auto px = reinterpret_cast<const std::uint32_t*>(row)[x];
    return Vector3(((px >> 16) & 0xFF) / 255.0, ((px >> 8) & 0xFF) / 255.0, (px & 0xFF) / 255.0);
  }

 private:
  cairo_surface_t* s_;
};

}  // namespace dodeca::test_support
