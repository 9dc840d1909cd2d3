// libFuzzer target for the `--set KEY=VALUE` override parser (api::apply_overrides, the CLI's
// --set and Python's module=): the input is split at newlines into overrides applied to the
// quadrotor. Each list must either give a configuration whose module parameters are valid or raise
// InputError with a message — never crash, hang or raise anything else. Seeds: corpus-override/.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "dodeca/api/config_source.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/status.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dodeca::Configuration base = dodeca::builtin("quadrotor");
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> overrides;
  for (std::string line; std::getline(in, line);) overrides.push_back(line);
  try {
    const dodeca::Configuration c = dodeca::api::apply_overrides(base, overrides);
    // What was accepted must survive the file format (the parameters are re-validated there).
    (void)dodeca::config_from_json(dodeca::config_to_json(c));
  } catch (const dodeca::InputError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
