#pragma once
/// @file Capability "render": a picture of a configuration (render/vehicle_render.hpp), with the
/// options of `dodeca render` as a request of the schema (schema.hpp).

#include <string>

#include "dodeca/api/schema.hpp"
#include "dodeca/render/vehicle_render.hpp"

namespace dodeca::api {

struct RenderRequest {
  std::string view = "iso";  ///< iso | top | front
  int width = 900;           ///< pixels; the height follows the vehicle
  bool labels = true;        ///< the module indices
};

/// The options of `render`.
[[nodiscard]] const Schema<RenderRequest>& render_schema();

/// The renderer's options of a request. @throws InputError naming the option.
[[nodiscard]] render::RenderOptions render_options(const RenderRequest& q);

}  // namespace dodeca::api
