#pragma once
/// @file The JSON bodies of the designer's API turned into the api module's requests
/// (docs/designer.md). Every key is an option of the matching CLI verb spelt with underscores;
/// unknown keys, wrong types and values beyond the server's limits are errors naming the key.

#include <nlohmann/json.hpp>
#include <string>

#include "dodeca/api/allocate.hpp"
#include "dodeca/api/export.hpp"
#include "dodeca/api/optimize.hpp"
#include "dodeca/api/simulate.hpp"
#include "dodeca/api/structure.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/server/server_options.hpp"

namespace dodeca::server {

/// A request body as a JSON object. @throws InputError "request body: ..." when it is not JSON
/// (with the parser's position) or not an object.
[[nodiscard]] nlohmann::json parse_body(const std::string& body);

/// The whole of POST /api/evaluate but the HTTP: the body parsed, its size checked, evaluated and
/// written as the response JSON. @throws InputError / InfeasibleError like the api.
[[nodiscard]] nlohmann::json evaluate_body(const std::string& body, const ServerOptions& options);

/// Checks that a configuration object (the body of /api/evaluate) has at most
/// options.max_modules modules. @throws InputError naming `modules`.
void check_size(const nlohmann::json& config, const ServerOptions& options);

/// body["config"]: a built-in name or a configuration object (the file format).
/// @throws InputError with the parser's message (naming the JSON path inside the configuration),
/// or naming `config` when it is missing, of the wrong type or too large.
[[nodiscard]] Configuration config_of(const nlohmann::json& body, const ServerOptions& options);

/// {config, method, s, solver, max_iterations, hover_input, global_authority, failures}.
[[nodiscard]] api::AllocateRequest allocate_request(const nlohmann::json& body);

/// {config, load_case, backend, balanced_only, relative, modal}.
[[nodiscard]] api::StructureRequest structure_request(const nlohmann::json& body);

/// /api/simulate: the request and the number of series points to return.
struct SimulateCall {
  api::SimulateRequest request;
  int points = 500;
};
/// {config, scenario, duration, wake, wake_loss, allocation, allocator, motor_tau, dt,
/// failed_rotor, event_time, noise, seed, wind, payload_kg, payload_time, points}; duration at
/// most options.max_simulate_seconds, dt at least kMinSimulateDt, points at most max_series_points.
[[nodiscard]] SimulateCall simulate_request(const nlohmann::json& body, const ServerOptions& options);

/// Smallest integration step /api/simulate accepts (s): with the duration limit it bounds the work.
inline constexpr double kMinSimulateDt = 1e-4;

/// {config, allocation} with the format from the path.
[[nodiscard]] api::ExportRequest export_request(const nlohmann::json& body, const std::string& format);

/// {config (optional: module parameters, and the start with start = true), start, modules, dof,
/// objective, method, time_limit, threads, seed, iterations, min_authority ["AXIS=VALUE", ...],
/// layers, wake, hover, s, graph_radius, warm_start, max_hover_deflection}; time_limit at most
/// options.max_job_seconds, threads at most options.max_job_threads.
[[nodiscard]] api::OptimizeRequest optimize_request(const nlohmann::json& body, const ServerOptions& options);

}  // namespace dodeca::server
