#pragma once
/// @file The cairo back-end: SVG and PNG files chosen by file extension.

#include <functional>
#include <string>

#include "dodeca/render/painter.hpp"

namespace dodeca::render {

enum class ImageFormat { kSvg, kPng };

/// Format from the extension of `path` (".svg" or ".png", case-insensitive).
/// @throws InputError "output file 'x.jpg': unsupported extension '.jpg' (expected .svg or .png)".
[[nodiscard]] ImageFormat image_format_for_path(const std::string& path);

/// Creates a `width_px` × `height_px` surface of the format of `path`, fills it with `background`,
/// calls `draw` with a canvas on it and writes the file.
/// @throws InputError for a bad extension, a size outside [1, 20000] or a file that cannot be written.
void write_image(const std::string& path, int width_px, int height_px, const Rgba& background,
                 const std::function<void(Canvas&)>& draw);

}  // namespace dodeca::render
