#include "dodeca/config/json_text.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include "dodeca/status.hpp"

namespace dodeca {
namespace {

using nlohmann::json;

constexpr const char* kBom = "\xEF\xBB\xBF";

/// Length of the UTF-8 sequence starting at text[i] (RFC 3629: no overlongs, no surrogates,
/// nothing above U+10FFFF), or 0 if it is malformed.
std::size_t utf8_sequence(const std::string& text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

/// One open object or array while parsing, for the JSON path of a duplicate key.
struct Frame {
  bool object = false;
  std::set<std::string> keys;
  std::string key;    ///< the current key of an object
  long index = -1;    ///< the current element of an array
};

/// "modules[1]" of the innermost open value (stack[0] is the document, stack[1] its root value).
std::string path_of(const std::vector<Frame>& stack, const std::string& root) {
  std::string p;
  for (std::size_t d = 1; d + 1 < stack.size(); ++d) {
    const Frame& f = stack[d];
    if (f.object)
      p += (p.empty() ? "" : ".") + f.key;
    else
      p += "[" + std::to_string(f.index) + "]";
  }
  return p.empty() ? root : p;
}

}  // namespace

std::size_t first_invalid_utf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string::npos;
}

std::string read_text_file(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path + ": cannot open file (" + (ec ? ec.message() : "no such file") + ")");
  if (fs::is_directory(st)) throw InputError(path + ": is a directory, not a file");
  if (fs::is_regular_file(st)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes)
      throw InputError(path + ": file is " + std::to_string(size) + " bytes, more than the limit of " +
                       std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  // Read at most max_bytes + 1 so that a pipe or a growing file cannot exhaust memory either.
  std::string text;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    text.append(buf.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(path + ": file is more than the limit of " + std::to_string(max_bytes) + " bytes");
  }
  if (in.bad()) throw InputError(path + ": error while reading the file");
  return text;
}

json parse_json_strict(const std::string& raw, const std::string& root) {
  const bool bom = raw.compare(0, 3, kBom) == 0;
  const std::string text = bom ? raw.substr(3) : raw;
  if (const std::size_t bad = first_invalid_utf8(text); bad != std::string::npos) {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < bad; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
        ++col;
      }
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
    throw InputError("not UTF-8: invalid byte " + std::string(hex) + " at line " + std::to_string(line) + ", column " +
                     std::to_string(col));
  }
  std::vector<Frame> stack(1);
  const json::parser_callback_t cb = [&stack, &root](int depth, json::parse_event_t ev, json& parsed) {
    if (depth > kMaxJsonDepth)
      throw InputError(root + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    Frame& top = stack.back();
    const bool starts_value = ev == json::parse_event_t::object_start || ev == json::parse_event_t::array_start ||
                              ev == json::parse_event_t::value;
    if (starts_value && !top.object) ++top.index;
    switch (ev) {
      case json::parse_event_t::object_start: stack.push_back(Frame{true, {}, {}, -1}); break;
      case json::parse_event_t::array_start: stack.push_back(Frame{false, {}, {}, -1}); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (stack.size() > 1) stack.pop_back();
        break;
      case json::parse_event_t::key: {
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second)
          throw InputError(path_of(stack, root) + ": duplicate key \"" + top.key + "\" (each key may appear once)");
        break;
      }
      case json::parse_event_t::value: break;
    }
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number beyond double
    throw InputError(std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace dodeca
