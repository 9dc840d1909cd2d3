#pragma once
// Shared certification cases of the certify tests (certify_test.cpp, certify_peers_test.cpp).

#include "dodeca/optimize/certify.hpp"

namespace dodeca::optimize::test_cases {

/// Every 4-module vehicle, 4DOF, torque: proven within seconds (equal to the enumeration).
inline CertifyOptions four_modules_4dof() {
  CertifyOptions o;
  o.modules = 4;
  o.constraints.dof = 4;
  return o;
}

}  // namespace dodeca::optimize::test_cases
