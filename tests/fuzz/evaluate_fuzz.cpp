// libFuzzer target for the HTTP API's request bodies: POST /api/evaluate without the socket
// (server::evaluate_body, the function its route calls). Any body must give a response object or
// raise InputError / InfeasibleError (the route's 400 and 422) with a message — never crash, hang
// or raise anything else (which the server would answer with 500). Seeds: corpus-evaluate/.

#include <cstddef>
#include <cstdint>
#include <string>

#include "dodeca/server/requests.hpp"
#include "dodeca/status.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const dodeca::server::ServerOptions options;
  const std::string body(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json j = dodeca::server::evaluate_body(body, options);
    if (!j.is_object()) __builtin_trap();
  } catch (const dodeca::InputError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
  } catch (const dodeca::InfeasibleError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
