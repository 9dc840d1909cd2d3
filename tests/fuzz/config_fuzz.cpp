// libFuzzer target for the configuration parser (docs/configuration.md): any byte string must either parse to a
// valid configuration or raise InputError with a message — never crash, hang or raise anything else.
// Target config_fuzz of a clang build with DODECA_BUILD_FUZZ=ON; `make fuzz [FUZZ_SECONDS=N]` builds and runs
// it. Seeds: tests/fuzz/corpus/, examples/*.json and tests/data/bad/.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "dodeca/config/config_io.hpp"
#include "dodeca/status.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // The loader's own path from text (load_config_file reads the file, then this): the strict
    // JSON checks (UTF-8, duplicate keys, depth, overflow) and the configuration's validation.
    const dodeca::Configuration c = dodeca::config_from_text(text);
    // A parsed configuration must round-trip exactly.
    const auto out = dodeca::config_to_json(c);
    if (dodeca::config_to_json(dodeca::config_from_json(out)) != out) __builtin_trap();
  } catch (const dodeca::InputError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
