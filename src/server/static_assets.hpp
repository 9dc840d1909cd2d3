#pragma once
// The built page held in memory: every file of the web folder read once at start, so that no
// request touches the file system.

#include <map>
#include <string>

namespace dodeca::server {

struct Asset {
  std::string content;
  std::string mime;
};

/// Most bytes read from the web folder (the bundle is about 1 MiB).
inline constexpr std::size_t kMaxAssetBytes = 64u << 20;

/// The regular files under `dir`, keyed by their URL path ("/index.html", "/assets/app.js").
/// @throws InputError naming --web-dir when the folder cannot be read or is over kMaxAssetBytes.
[[nodiscard]] std::map<std::string, Asset> load_assets(const std::string& dir);

/// MIME type of a file name by its extension (application/octet-stream when unknown).
[[nodiscard]] std::string mime_type(const std::string& name);

}  // namespace dodeca::server
