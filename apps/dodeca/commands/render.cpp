// `dodeca render CONFIG -o FILE.svg|FILE.png`: a picture of a configuration (docs/render.md).

#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "schema_options.hpp"
#include "dodeca/api/render.hpp"

namespace dodeca::cli {
namespace {

struct RenderArgs {
  ConfigArgs config;
  SchemaOptions<api::RenderRequest> options;  ///< view, width, labels (api::render_schema)
  std::string out;
  bool json = false;
};

nlohmann::json overlaps_json(const std::vector<render::RotorOverlap>& overlaps) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& o : overlaps) {
    arr.push_back({{"i", o.i}, {"j", o.j}, {"fraction", o.fraction}, {"area_m2", o.area_m2},
                   {"height_difference_m", o.height_difference_m}});
  }
  return arr;
}

void setup(CLI::App& app, ExitCode* code) {
  auto a = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render",
      "Draw a configuration: module frames (far edges lighter), rotor discs coloured by spin (CW blue, CCW "
      "orange), thrust directions, module indices, a scale bar in metres and a title. The top view hatches "
      "rotor discs that overlap seen from above (paper fig. 17). The format follows the extension of -o.");
  add_config_args(cmd, a->config);
  cmd->add_option("-o,--output", a->out, "output file, .svg or .png")->required();
  a->options.add(cmd, api::render_schema());
  cmd->add_flag("--json", a->json, "print {\"file\", \"view\", \"width\", \"height\", \"overlaps\": [...]}");
  cmd->callback([a, code] {
    api::RenderRequest q;
    a->options.apply(q);
    const render::RenderOptions o = api::render_options(q);
    api::refuse_input_as_output(a->config, "-o", a->out);
    (void)render::image_format_for_path(a->out);  // reject a bad extension before loading anything
    const Configuration c = load_config_args(a->config);
    const render::RenderResult r = render::render_vehicle(c, o, a->out);
    if (a->json) {
      print_json({{"file", r.path}, {"view", render::view_name(r.view)}, {"width", r.layout.width_px},
                  {"height", r.layout.height_px}, {"overlaps", overlaps_json(r.overlaps)}});
    } else {
      std::cout << "wrote " << r.path << " (" << render::view_name(r.view) << " view, " << r.layout.width_px << " x "
                << r.layout.height_px << " px)\n";
      if (r.overlaps.empty()) {
        std::cout << "no rotor-disc overlap in the top view\n";
      } else {
        Table t({"i", "j", "overlap fraction", "area (m^2)", "z_j - z_i (m)"});
        for (const auto& ov : r.overlaps) {
          t.add_row({std::to_string(ov.i), std::to_string(ov.j), fmt(ov.fraction, 3), fmt(ov.area_m2, 4),
                     fmt(ov.height_difference_m, 3)});
        }
        std::cout << "rotor-disc overlaps in the top view (fig. 17):\n" << t.str();
      }
    }
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("render", setup);

}  // namespace
}  // namespace dodeca::cli
