#pragma once
/// @file Reading JSON that a user wrote: strict text checks before and while parsing, shared by the
/// configuration files and the HTTP request bodies (docs/configuration.md, "What is rejected").

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace dodeca {

/// Largest configuration file read (64 MiB: far beyond any vehicle, small enough to read whole).
inline constexpr std::uintmax_t kMaxConfigFileBytes = std::uintmax_t{64} << 20;

/// Deepest nesting of arrays and objects accepted (a configuration needs 4; the limit keeps a
/// hostile file from exhausting the stack of the recursive parts of the JSON library).
inline constexpr int kMaxJsonDepth = 64;

/// The bytes of `path` (at most `max_bytes`). @throws InputError "<path>: ..." when it is a
/// directory, missing, unreadable or larger than `max_bytes`.
[[nodiscard]] std::string read_text_file(const std::string& path, std::uintmax_t max_bytes = kMaxConfigFileBytes);

/// Parses JSON text strictly: a leading UTF-8 byte-order mark is skipped; the text must be UTF-8;
/// no object may repeat a key; nesting is at most kMaxJsonDepth; numbers must fit a double. @throws InputError "not UTF-8: ...",
/// "<json path>: duplicate key ..." (`root` names the top-level value) or "not valid JSON: ..."
/// (with line and column).
[[nodiscard]] nlohmann::json parse_json_strict(const std::string& text, const std::string& root = "configuration");

/// Byte offset of the first byte of `text` that is not part of well-formed UTF-8, or npos.
[[nodiscard]] std::size_t first_invalid_utf8(const std::string& text);

}  // namespace dodeca
