#pragma once
/// @file Keeping the heap's freed pages mapped while solvers re-allocate their workspaces.
///
/// The certified branch and bound solves hundreds of thousands of small LPs; each Clp solve
/// allocates and frees its factorization arrays (about 0.5 MB at 6 modules). With glibc's
/// default thresholds every such free in a worker thread hands the pages back to the kernel
/// (madvise) and the next solve faults them in again: measured at 6 modules, 50 000 madvise calls
/// and 4.7 million page faults in 100 s, 13 % of the run in the kernel. Raising malloc's mmap and
/// trim thresholds keeps those pages mapped. The setting is process-wide, so the library does not
/// apply it by itself: the dodeca executables call this at start, and a program that embeds the
/// library and runs `certify` at length may call it too (the MIP gains less: 3 % of its time is in
/// the kernel at 6 modules).

namespace dodeca::optimize {

/// Blocks up to this size come from the heap rather than from their own mapping (glibc's default
/// is 128 KiB, raised dynamically up to 32 MiB).
inline constexpr long kSolverMmapThresholdBytes = 4L << 20;
/// Free memory at the top of a heap is returned to the kernel only above this size, so at most
/// this much stays mapped and unused per heap (glibc's default: 128 KiB, or twice the dynamic
/// mmap threshold).
inline constexpr long kSolverTrimThresholdBytes = 16L << 20;

/// Sets glibc malloc's mmap threshold to 4 MiB and its trim threshold to 16 MiB
/// (kSolverMmapThresholdBytes, kSolverTrimThresholdBytes) for the whole process, so that memory the
/// solvers free and re-allocate stays mapped: `certify` at 6 modules, 6DOF, runs its branch and
/// bound 1.16× faster. Call it once, before. Returns false where the C library offers no such
/// setting (then nothing changes; results never depend on it, only speed).
bool tune_allocator_for_solvers() noexcept;

}  // namespace dodeca::optimize
