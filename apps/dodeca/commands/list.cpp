// `dodeca list`: the built-in configurations (docs/configuration.md, built-ins).

#include <iostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"

namespace dodeca::cli {
namespace {

struct ListOptions {
  bool json = false;
};

void setup(CLI::App& app, ExitCode* code) {
  auto opt = std::make_shared<ListOptions>();
  auto* cmd = app.add_subcommand("list", "List the built-in configurations (usable as CONFIG by every verb)");
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->callback([opt, code] {
    nlohmann::json arr = nlohmann::json::array();
    Table t({"name", "modules", "layers", "dof", "description"});
    for (const auto& b : builtin_list()) {
      const Configuration c = builtin(b.name);
      const int dof = degrees_of_freedom(actuation_matrix(c));
      arr.push_back({{"name", b.name}, {"description", b.description}, {"modules", c.size()},
                     {"layers", c.num_layers()}, {"dof", dof}});
      t.add_row({b.name, std::to_string(c.size()), std::to_string(c.num_layers()), std::to_string(dof), b.description});
    }
    if (opt->json)
      print_json({{"configurations", arr}});
    else
      std::cout << t.str();
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("list", setup);

}  // namespace
}  // namespace dodeca::cli
