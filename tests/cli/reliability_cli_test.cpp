// Hostile input on every verb: the option catalogue tests/data/bad/options.tsv (each line a
// command, its exit code and a fragment of its message), files the loader must refuse, outputs
// that must not overwrite their input, and output files that are never left half-written.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace dodeca {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;

/// A fresh empty folder holding a copy of an example configuration as input.json.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dodeca_reliability_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(fs::path(DODECA_SOURCE_DIR) / "examples" / "tetra-quad-tilted.json", d / "input.json");
  return d;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

int count_catalogue_lines(const fs::path& tsv) {
  std::ifstream in(tsv);
  std::string line;
  int n = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

// options.tsv: ARGS <TAB> EXIT <TAB> FRAGMENT; @TMP@ is a scratch folder holding input.json.
TEST(CliReliability, OptionCatalogueExitsWithTheMessage) {
  const fs::path tmp = scratch("options");
  std::ifstream tsv(fs::path(DODECA_TEST_DATA) / "bad" / "options.tsv");
  ASSERT_TRUE(tsv);
  std::string line;
  int n = 0;
  while (std::getline(tsv, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    ASSERT_NE(t2, std::string::npos) << line;
    const std::string args = replace_all(line.substr(0, t1), "@TMP@", tmp.string());
    const std::string code = line.substr(t1 + 1, t2 - t1 - 1);
    const std::string fragment = replace_all(line.substr(t2 + 1), "@TMP@", tmp.string());
    const auto res = run_cli(args);
    EXPECT_EQ(std::to_string(res.exit_code), code) << args << "\n" << res.err;
    EXPECT_NE(res.err.find(fragment), std::string::npos) << args << "\nexpected: " << fragment << "\ngot: " << res.err;
    EXPECT_EQ(res.err.find("internal error"), std::string::npos) << args;
    ++n;
  }
  EXPECT_GE(n, 50);
  // The input was never overwritten by a command that named it as its output.
  EXPECT_EQ(read_file(tmp / "input.json"),
            read_file(fs::path(DODECA_SOURCE_DIR) / "examples" / "tetra-quad-tilted.json"));
  fs::remove_all(tmp);
}

TEST(CliReliability, TheCatalogueHasAtLeastEightyCases) {
  const fs::path dir = fs::path(DODECA_TEST_DATA) / "bad";
  EXPECT_GE(count_catalogue_lines(dir / "expected.tsv") + count_catalogue_lines(dir / "options.tsv"), 80);
}

TEST(CliReliability, DirectoriesAndOversizedFilesAreRefusedByName) {
  const fs::path tmp = scratch("files");
  auto res = run_cli("info " + tmp.string());
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_EQ(res.err, "dodeca: error: " + tmp.string() + ": is a directory, not a file\n");
  const fs::path big = tmp / "big.json";
  std::ofstream(big) << "{";
  fs::resize_file(big, (std::uintmax_t{64} << 20) + 1);  // sparse: no 64 MiB written to disk
  res = run_cli("info " + big.string());
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_EQ(res.err, "dodeca: error: " + big.string() + ": file is 67108865 bytes, more than the limit of 67108864 bytes\n");
  if (::geteuid() != 0) {  // root reads every file
    const fs::path locked = tmp / "locked.json";
    fs::copy_file(tmp / "input.json", locked);
    fs::permissions(locked, fs::perms::none);
    res = run_cli("info " + locked.string());
    EXPECT_EQ(res.exit_code, 2);
    EXPECT_EQ(res.err, "dodeca: error: " + locked.string() + ": cannot open file (Permission denied)\n");
  }
  fs::remove_all(tmp);
}

TEST(CliReliability, AFailedWriteLeavesNoFileBehind) {
  const fs::path tmp = scratch("atomic");
  // A missing folder is an error naming the option; a successful write leaves only the file.
  auto res = run_cli("export quadrotor --format urdf -o " + (tmp / "missing" / "q.urdf").string());
  EXPECT_EQ(res.exit_code, 2);
  res = run_cli("export quadrotor --format urdf -o " + (tmp / "q.urdf").string());
  ASSERT_EQ(res.exit_code, 0) << res.err;
  int files = 0;
  for (const auto& e : fs::directory_iterator(tmp)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 2);  // input.json and q.urdf, no temporary file
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace dodeca
