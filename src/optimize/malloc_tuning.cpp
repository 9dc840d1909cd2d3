#include "dodeca/optimize/malloc_tuning.hpp"

#include <cstdlib>  // defines __GLIBC__ (on glibc), which the #if below tests

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace dodeca::optimize {

bool tune_allocator_for_solvers() noexcept {
#if defined(__GLIBC__)
  // Setting either threshold also turns off glibc's dynamic adjustment of both, so both are set.
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, static_cast<int>(kSolverMmapThresholdBytes)) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, static_cast<int>(kSolverTrimThresholdBytes)) == 1;
  return mmap_set && trim_set;
#else
  return false;
#endif
}

}  // namespace dodeca::optimize
