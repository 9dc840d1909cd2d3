// `dodeca list`: the built-in configurations (docs/configuration.md, built-ins).

#include <iostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/api/info.hpp"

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
    const nlohmann::json list = api::builtins_json();
    if (opt->json) {
      print_json(list);
    } else {
      Table t({"name", "modules", "layers", "dof", "description"});
      for (const auto& b : list["configurations"])
        t.add_row({b["name"].get<std::string>(), std::to_string(b["modules"].get<int>()),
                   std::to_string(b["layers"].get<int>()), std::to_string(b["dof"].get<int>()),
                   b["description"].get<std::string>()});
      std::cout << t.str();
    }
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("list", setup);

}  // namespace
}  // namespace dodeca::cli
