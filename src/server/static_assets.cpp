#include "static_assets.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dodeca/status.hpp"

namespace dodeca::server {

std::string mime_type(const std::string& name) {
  static const std::map<std::string, std::string> kTypes{
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},   {".json", "application/json"},
      {".png", "image/png"},                 {".svg", "image/svg+xml"},
      {".map", "application/json"},          {".ico", "image/x-icon"}};
  const auto it = kTypes.find(std::filesystem::path(name).extension().string());
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

std::map<std::string, Asset> load_assets(const std::string& dir) {
  namespace fs = std::filesystem;
  std::map<std::string, Asset> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("--web-dir " + dir + ": not a folder");
  std::size_t total = 0;
  for (fs::recursive_directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
    if (ec) throw InputError("--web-dir " + dir + ": " + ec.message());
    if (!it->is_regular_file()) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    if (!in) throw InputError("--web-dir: cannot read " + it->path().string());
    Asset a{s.str(), mime_type(it->path().filename().string())};
    total += a.content.size();
    if (total > kMaxAssetBytes) throw InputError("--web-dir " + dir + ": more than 64 MiB of files");
    std::string url(1, '/');  // not "/" + ...: GCC 12 warns falsely (-Wrestrict)
    url += fs::relative(it->path(), dir).generic_string();
    out[url] = std::move(a);
  }
  return out;
}

}  // namespace dodeca::server
