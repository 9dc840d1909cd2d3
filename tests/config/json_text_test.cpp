// Strict JSON reading (json_text.hpp) and all-or-nothing output files (atomic_file.hpp).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "dodeca/atomic_file.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/config/json_text.hpp"
#include "dodeca/status.hpp"
#include "../support/input_error.hpp"

namespace dodeca {
namespace {

using dodeca::test_support::input_error_of;

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh empty folder under the system temporary directory.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dodeca_json_text_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(JsonText, Utf8ValidatorAcceptsWellFormedAndFindsTheFirstBadByte) {
  EXPECT_EQ(first_invalid_utf8("plain ascii"), std::string::npos);
  EXPECT_EQ(first_invalid_utf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"), std::string::npos);  // é € 😀
  EXPECT_EQ(first_invalid_utf8("ab\xE9z"), 2u);                 // Latin-1 é
  EXPECT_EQ(first_invalid_utf8("a\xC0\xAF"), 1u);               // overlong '/'
  EXPECT_EQ(first_invalid_utf8("a\xED\xA0\x80"), 1u);           // UTF-16 surrogate
  EXPECT_EQ(first_invalid_utf8("a\xF4\x90\x80\x80"), 1u);       // above U+10FFFF
  EXPECT_EQ(first_invalid_utf8("abc\xE2\x82"), 3u);             // truncated at the end
}

TEST(JsonText, ByteOrderMarkIsSkipped) {
  const auto j = parse_json_strict("\xEF\xBB\xBF{\"a\": 1}");
  EXPECT_EQ(j["a"], 1);
  // Only at the start: elsewhere U+FEFF is a character, not whitespace.
  EXPECT_EQ(input_error_of([] { (void)parse_json_strict("{\"a\": \xEF\xBB\xBF 1}"); }).rfind("not valid JSON", 0), 0u);
}

TEST(JsonText, DuplicateKeysAreNamedWithTheirPath) {
  EXPECT_EQ(input_error_of([] { (void)parse_json_strict(R"({"a": 1, "a": 2})"); }),
            "configuration: duplicate key \"a\" (each key may appear once)");
  EXPECT_EQ(input_error_of([] { (void)parse_json_strict(R"({"m": [{"x": 1}, {"y": 1, "y": 1}]})"); }),
            "m[1]: duplicate key \"y\" (each key may appear once)");
  EXPECT_EQ(input_error_of([] { (void)parse_json_strict(R"({"m": {"t": {"w": 1, "w": 1}}})", "request body"); }),
            "m.t: duplicate key \"w\" (each key may appear once)");
  // The same key in different objects is fine.
  EXPECT_NO_THROW((void)parse_json_strict(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 3}, {"k": 4}]})"));
}

TEST(JsonText, NestingAndNumbersAreBounded) {
  const std::string ok = std::string(kMaxJsonDepth - 1, '[') + std::string(kMaxJsonDepth - 1, ']');
  EXPECT_NO_THROW((void)parse_json_strict(ok));
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(input_error_of([&] { (void)parse_json_strict(deep); }),
            "configuration: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  EXPECT_NE(input_error_of([] { (void)parse_json_strict("[1e999]"); }).find("number overflow"), std::string::npos);
}

TEST(JsonText, ReadTextFileRefusesDirectoriesAndLargeFiles) {
  const fs::path d = scratch("read");
  EXPECT_EQ(input_error_of([&] { (void)read_text_file(d.string()); }), d.string() + ": is a directory, not a file");
  const fs::path f = d / "big.json";
  std::ofstream(f) << std::string(2000, ' ');
  EXPECT_EQ(read_text_file(f.string(), 2000).size(), 2000u);
  EXPECT_EQ(input_error_of([&] { (void)read_text_file(f.string(), 1999); }),
            f.string() + ": file is 2000 bytes, more than the limit of 1999 bytes");
  EXPECT_EQ(input_error_of([&] { (void)read_text_file((d / "missing.json").string()); }).rfind((d / "missing.json").string() + ": cannot open file", 0), 0u);
  fs::remove_all(d);
}

TEST(JsonText, ConfigurationWithBomLoads) {
  const fs::path d = scratch("bom");
  const Configuration c = builtin("tetra-quad");
  const fs::path f = d / "with-bom.json";
  std::ofstream(f, std::ios::binary) << "\xEF\xBB\xBF" << config_to_json(c).dump(1);
  const Configuration back = load_config_file(f.string());
  EXPECT_EQ(back.size(), c.size());
  EXPECT_EQ(back.name(), c.name());
  fs::remove_all(d);
}

TEST(AtomicFile, CommitReplacesTheTargetAndLeavesNoTemporaryFile) {
  const fs::path d = scratch("atomic");
  const fs::path f = d / "out.txt";
  std::ofstream(f) << "old";
  {
    AtomicFile a(f);
    ASSERT_TRUE(a.ok());
    EXPECT_EQ(a.temp_path().parent_path(), d);  // same folder: the rename is atomic
    a.stream() << "new content";
    EXPECT_EQ(slurp(f), "old");  // nothing visible before commit
    EXPECT_TRUE(a.commit());
  }
  EXPECT_EQ(slurp(f), "new content");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  fs::remove_all(d);
}

TEST(AtomicFile, AnAbandonedWriteKeepsTheOldFile) {
  const fs::path d = scratch("abandon");
  const fs::path f = d / "out.txt";
  std::ofstream(f) << "old";
  {
    AtomicFile a(f);
    a.stream() << "half of it";
    // no commit: an exception unwinding through here, say
  }
  EXPECT_EQ(slurp(f), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  EXPECT_FALSE(write_file_atomically(d / "no-such-folder" / "x.txt", "x"));
  EXPECT_FALSE(AtomicFile(d / "no-such-folder" / "x.txt").ok());
  fs::remove_all(d);
}

}  // namespace
}  // namespace dodeca
