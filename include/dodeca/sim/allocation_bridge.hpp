#pragma once
/// @file Plugs the allocation library's matrices (Section III.B: pinv, Programs III.2–III.4) into
/// the simulator's real-time allocator interface.

#include "dodeca/allocation/allocate.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/sim/simulator.hpp"

namespace dodeca::sim {

/// A factory whose allocator for the nominal actuation matrix of `c` is the matrix of `method`
/// computed by dodeca::allocation::allocate (u = u^h + C (t − t^h), a-posteriori scaling).
/// After a rotor failure (any other actuation matrix) it falls back to the pseudo-inverse
/// around the re-computed hover input. @throws InfeasibleError / SolverError when the method's
/// program has no solution, InputError for bad options.
[[nodiscard]] AllocatorFactory method_allocator_factory(const Configuration& c, allocation::Method method,
                                                        const allocation::AllocateOptions& options = {});

/// The real-time allocators of the allocation library (include/dodeca/allocation/realtime.hpp).
enum class RealtimeAllocator {
  kMatrix,      ///< sim::MatrixAllocator: thrust-priority a-posteriori scaling (this module)
  kSequential,  ///< allocation::SequentialAllocator: prioritised axis groups
  kWls,         ///< allocation::WlsAllocator: box-constrained weighted least squares (active set)
};
[[nodiscard]] const char* to_string(RealtimeAllocator k) noexcept;
/// "matrix" | "sequential" | "wls". @throws InputError naming `--allocator` otherwise.
[[nodiscard]] RealtimeAllocator realtime_allocator_from_string(const std::string& s);

/// Wraps a factory so that its allocation matrix and hover input feed the chosen real-time
/// allocator (kMatrix returns `base` unchanged; an empty `base` means the pseudo-inverse).
[[nodiscard]] AllocatorFactory realtime_allocator_factory(RealtimeAllocator kind, AllocatorFactory base = {});

}  // namespace dodeca::sim
