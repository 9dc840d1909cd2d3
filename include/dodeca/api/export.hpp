#pragma once
/// @file Capability "export": a configuration as a flight-stack or tool file (ArduPilot scripting
/// frame, PX4 control-allocation parameters, URDF, glTF 2.0), generated as text and validated by
/// the format's own parser where one exists (liburdfdom, tinygltf).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dodeca/api/schema.hpp"
#include "dodeca/config/configuration.hpp"

namespace dodeca::api {

/// The single-file formats: ardupilot-lua, ardupilot-params, px4-params, urdf, gltf, mjcf, sdf.
[[nodiscard]] const std::vector<std::string>& export_formats();

/// The formats that write several files into a directory (`-o DIR`): c (the C allocator,
/// dodeca_allocator.h and dodeca_allocator.c).
[[nodiscard]] const std::vector<std::string>& directory_export_formats();

/// True for a format of directory_export_formats().
[[nodiscard]] bool is_directory_format(const std::string& format);

struct ExportRequest {
  std::string format;                 ///< one of export_formats() or directory_export_formats()
  std::string allocation = "pinv";    ///< ardupilot-lua, ardupilot-params and c: pinv | sphere | ellipse | power
  std::string precision = "float";    ///< c: float | double
};

/// The options of `export` (CLI, Python, HTTP). Its finish step refuses `precision` for a format
/// other than c.
[[nodiscard]] const Schema<ExportRequest>& export_schema();

/// One file of an export.
struct ExportFile {
  std::string filename;
  std::string text;
};

struct ExportReport {
  std::string name;
  std::string format;
  std::string text;                   ///< the file's content (c: the source dodeca_allocator.c)
  std::string filename;               ///< a download name: <configuration name>.<extension> (c: dodeca_allocator.c)
  std::string validation;             ///< what the format's parser found, or the key parameter
  std::vector<std::string> warnings;
  int dof = 0;
  int modules = 0;
  /// Directory formats: every file written into the -o directory, in order (c: the header, then
  /// the source); empty for a single-file format.
  std::vector<ExportFile> files;
  std::string allocation;             ///< c: the method of the allocation matrix C
  std::string precision;              ///< c: float | double
  std::string config_hash;            ///< c: FNV-1a of the configuration file's text, as in the header
  int iteration_bound = 0;            ///< c: DODECA_WLS_MAX_ITERATIONS
};

/// Generates the export. @throws InputError for an unknown format, allocation method or
/// precision, or a vehicle the format cannot hold (c: more than io::kCAllocatorMaxRotors rotors);
/// InfeasibleError / SolverError when the chosen allocation program has no solution.
[[nodiscard]] ExportReport export_config(const Configuration& c, const ExportRequest& request);

/// Writes the export's text to `path`; for a directory format, every file of `files` into the
/// directory `path`, created if missing, each file atomically. @throws InputError naming `-o`
/// and the file or directory if it cannot be written.
void write_export(const ExportReport& r, const std::string& path);

/// The `dodeca export --json` object: name, format, file, bytes, dof, modules, validation,
/// warnings; for a directory format (file = the directory, bytes = all files together) also
/// files (path and bytes of each), allocation, precision, config_hash and iteration_bound.
[[nodiscard]] nlohmann::json to_json(const ExportReport& r, const std::string& file);

}  // namespace dodeca::api
