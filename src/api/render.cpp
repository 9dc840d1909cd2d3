#include "dodeca/api/render.hpp"

namespace dodeca::api {

const Schema<RenderRequest>& render_schema() {
  using R = RenderRequest;
  static const Schema<R> kSchema{
      "render",
      {
          {{"view", "", "iso (viewer azimuth -70 deg, elevation 28 deg), top (looking down -z) or front (looking along +y)",
            {}, {"iso", "top", "front"}, {}, ""},
           &R::view},
          {{"width", "px", "picture width; the height follows the vehicle", limits::kWidth, {}, {}, ""}, &R::width},
          {{"labels", "", "the module indices", {}, {}, {}, ""}, &R::labels},
      },
      {}};
  return kSchema;
}

render::RenderOptions render_options(const RenderRequest& q) {
  render::RenderOptions o;
  o.view = render::parse_view(q.view);
  check(limits::kWidth, q.width);
  o.width_px = q.width;
  o.labels = q.labels;
  return o;
}

}  // namespace dodeca::api
