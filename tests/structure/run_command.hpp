#pragma once
// Runs a shell command and returns its standard output (used by the tests that hand our exports to
// independent Python readers and oracles).

#include <array>
#include <cstdio>
#include <string>

namespace dodeca::structure::testing {

inline std::string run(const std::string& cmd) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  pclose(p);
  return out;
}

}  // namespace dodeca::structure::testing
