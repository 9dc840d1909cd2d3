#pragma once
/// @file The examples' main(): runs the body and maps dodeca's errors to the tool's exit codes
/// (2 bad input, 3 infeasible, 4 solver failure or anything else), printing the message.

#include <cstdio>
#include <exception>

#include "dodeca/status.hpp"

template <class Body>
int run_example(Body body) {
  try {
    body();
    return 0;
  } catch (const dodeca::InputError& e) {
    std::fprintf(stderr, "bad input: %s\n", e.what());
    return 2;
  } catch (const dodeca::InfeasibleError& e) {
    std::fprintf(stderr, "infeasible: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 4;
  }
}
