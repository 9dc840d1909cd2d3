// Determinism: the same inputs give byte-identical JSON across runs, timing fields aside (every
// key that holds seconds). The search is promised reproducible for a fixed seed, thread count and
// iteration budget (`dodeca optimize --help`), so it is run that way; the thread-count invariance
// of the exact global authority is tested in tests/allocation/zonotope_test.cpp.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace {

using dodeca::testing::run_cli;

/// True for keys that measure elapsed time ("seconds", "seconds_sigma1", "time_to_best_s", ...).
bool is_timing_key(const std::string& k) {
  return k.find("seconds") != std::string::npos || k == "time_to_best_s" || k == "elapsed_s";
}

void drop_timing(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (is_timing_key(it.key())) {
        it = j.erase(it);
      } else {
        drop_timing(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) drop_timing(e);
  }
}

/// The JSON of `dodeca <args> --json`, timing removed, as text.
std::string canonical_output(const std::string& args) {
  const auto r = run_cli(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << args << ": not JSON";
  drop_timing(j);
  return j.dump();
}

class DeterminismCli : public ::testing::TestWithParam<const char*> {};

TEST_P(DeterminismCli, TwoRunsGiveByteIdenticalJson) {
  const std::string first = canonical_output(GetParam());
  const std::string second = canonical_output(GetParam());
  EXPECT_GT(first.size(), 20u);  // a real result, not an empty object
  EXPECT_EQ(first, second) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(
    EveryVerb, DeterminismCli,
    ::testing::Values("info omni-12", "allocate omni-12 --method sphere", "allocate hexarotor-6dof --failures",
                      "allocate omni-12 --method ellipse --solver ipopt", "structure tetra-deca",
                      "simulate quadrotor --duration 2", "simulate hexarotor-6dof --duration 2 --allocator wls",
                      "optimize --modules 6 --dof 4 --objective torque --iterations 3000 --seed 5 --threads 2 --quiet"));

}  // namespace
