#pragma once
// The message of the InputError a call throws: the tests compare what a user would read.

#include <string>

#include "dodeca/status.hpp"

namespace dodeca::test_support {

/// The InputError's message, or "(no InputError)" if `f` returns normally (any other exception
/// goes on, failing the test).
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace dodeca::test_support
