#pragma once
/// @file Capability "export": a configuration as a flight-stack or tool file (ArduPilot scripting
/// frame, PX4 control-allocation parameters, URDF, glTF 2.0), generated as text and validated by
/// the format's own parser where one exists (liburdfdom, tinygltf).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dodeca/config/configuration.hpp"

namespace dodeca::api {

/// ardupilot-lua, px4-params, urdf, gltf.
[[nodiscard]] const std::vector<std::string>& export_formats();

struct ExportRequest {
  std::string format;                 ///< one of export_formats()
  std::string allocation = "pinv";    ///< ardupilot-lua: pinv | sphere | ellipse | power
};

struct ExportReport {
  std::string name;
  std::string format;
  std::string text;                   ///< the file's content
  std::string filename;               ///< a download name: <configuration name>.<extension>
  std::string validation;             ///< what the format's parser found, or the key parameter
  std::vector<std::string> warnings;
  int dof = 0;
  int modules = 0;
};

/// Generates the export. @throws InputError for an unknown format or allocation method;
/// InfeasibleError / SolverError when the chosen allocation program has no solution.
[[nodiscard]] ExportReport export_config(const Configuration& c, const ExportRequest& request);

/// Writes the export's text to `path`. @throws InputError naming `-o` and the file if it cannot
/// be written.
void write_export(const ExportReport& r, const std::string& path);

/// The `dodeca export --json` object: name, format, file, bytes, dof, modules, validation, warnings.
[[nodiscard]] nlohmann::json to_json(const ExportReport& r, const std::string& file);

}  // namespace dodeca::api
