#pragma once
/// @file The allocator of a configuration as C99 source for a flight controller: the matrix
/// method with thrust-priority scaling (sim::MatrixAllocator) and the box-constrained WLS
/// (allocation::WlsAllocator) with the configuration's data compiled in. Text out, like every
/// export (docs/exports.md, "On the flight controller").
///
/// The generated `dodeca_allocator.h` / `dodeca_allocator.c` use no heap, write no global
/// state (the caller owns `dodeca_wls_state`) and call nothing beyond <math.h>'s square root and
/// absolute value (sqrtf/fabsf in the float build, which contains no double arithmetic).

#include <string>

#include "dodeca/config/configuration.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io {

/// Largest rotor count the generated allocator accepts (its state stores one signed char and one
/// real per rotor, its WLS call keeps one real per rotor on the stack).
inline constexpr int kCAllocatorMaxRotors = 256;

/// Multiplier tolerance of the float build's active set (relative, as WlsOptions::dual_tolerance):
/// about 100 float round-off units, so that rounding cannot make a bound leave and re-enter the
/// working set. The double build uses the library's dual_tolerance.
inline constexpr double kCAllocatorFloatDualTolerance = 1e-5;

/// Numerical rank of the free columns in the generated WLS. Their Gram matrix A_F A_Fᵀ is
/// factorised axis by axis (Cholesky); a pivot above kCAllocator*GramTrust of its diagonal entry is
/// trusted. Below it the Gram matrix cannot tell a direction the free rotors lack (exact value 0)
/// from a weak one (float: its round-off is 1e-7 of the diagonal and more behind ill-conditioned
/// axes, while genuine pivots of dodeca's vehicles go down to 1e-8), so the part e of the axis the
/// axes before it do not explain is computed from the data, e = row_k − Σ_j c_j row_j (Gram-Schmidt
/// twice over the free inputs), and the axis is kept if |e| exceeds kCAllocator*RankTolerance ×
/// (|row_k| + Σ_j |c_j| |row_j|), the round-off of that combination (30 units), else dropped.
inline constexpr double kCAllocatorFloatGramTrust = 1e-3;
inline constexpr double kCAllocatorDoubleGramTrust = 1e-8;
inline constexpr double kCAllocatorFloatRankTolerance = 30 * 5.96e-8;
inline constexpr double kCAllocatorDoubleRankTolerance = 30 * 1.11e-16;

/// Steps of iterative refinement of each candidate solution of the generated WLS (against A_F, the
/// data): each shrinks the error of the subproblem's solution by about ε × cond(Lᵀ L + γ⁻¹ I), which
/// γ caps at 1e6 × σ_max² (float: 6e-2 per step at worst; double: 1e-10, one step suffices).
/// Refinement stops early once a step changes no input by more than this fraction of the input range.
inline constexpr int kCAllocatorFloatRefinements = 3;
inline constexpr int kCAllocatorDoubleRefinements = 2;
inline constexpr double kCAllocatorFloatRefineTolerance = 1e-6;
inline constexpr double kCAllocatorDoubleRefineTolerance = 1e-13;

/// Round-off floor of the generated WLS's Gram matrix, relative to Σ_i A_ki² (axis k over every
/// rotor): the rank-one additions and removals within a call leave about (changes) × ε × that on
/// an axis whose true value is zero, and a pivot below the floor is taken as zero.
inline constexpr double kCAllocatorFloatGramFloor = 1e-6;
inline constexpr double kCAllocatorDoubleGramFloor = 1e-13;

/// What the generated WLS solves; the api fills it from allocation::WlsOptions (the library's
/// WlsAllocator defaults), so that the generated code and the library solve the same problem.
struct CWlsParameters {
  Wrench axis_weights = Wrench::Ones();  ///< W_v diagonal
  double gamma = 0.0;                    ///< γ (> 0)
  int max_iterations = 0;                ///< the fixed iteration bound (≥ 1)
  double dual_tolerance = 0.0;           ///< relative multiplier tolerance of the double build
};

struct CAllocatorOptions {
  std::string allocation_name = "pinv";  ///< which method produced C (written in the header comment)
  bool double_precision = false;         ///< `double` and sqrt/fabs instead of `float` and sqrtf/fabsf
  CWlsParameters wls;
};

/// The two files of the export.
struct CAllocatorFiles {
  std::string header;       ///< dodeca_allocator.h
  std::string source;       ///< dodeca_allocator.c
  std::string config_hash;  ///< "fnv1a64:<16 hex digits>" of config_file_text(c)
  int dof = 0;              ///< DODECA_DOF: rank of M_tt, the dimension the WLS works in
};

inline constexpr const char* kCAllocatorHeaderName = "dodeca_allocator.h";
inline constexpr const char* kCAllocatorSourceName = "dodeca_allocator.c";

/// FNV-1a (64 bit) of `text` as "fnv1a64:" and 16 lower-case hex digits.
[[nodiscard]] std::string fnv1a64_hex(const std::string& text);

/// The generated allocator of `c` around the hover input `u_h` (M_tt u_h = t^h) with allocation
/// matrix `C` (n × 6, u = u^h + C (t − t^h)). The data written:
///   - M_tt (6 × n), C (rows of norm ≤ tol::kRankRelative × the largest set to zero, as
///     sim::MatrixAllocator does), u^h, t^h, u_min, u_max, W_v, γ, 1/σ_max(M_tt);
///   - the WLS in the DOF-dimensional range of W_v M_tt: an orthonormal basis K (DOF × 6: the
///     unit vectors of the rows of M_tt that are not zero when those span it, as for 4DOF vehicles
///     whose f_x, f_y rows vanish; else the leading left singular vectors), A = Kᵀ W_v M_tt / σ_max
///     (stored per rotor) and A u^h. ‖W_v (M_tt u − t)‖² differs from ‖A u − Kᵀ W_v t / σ_max‖²
///     σ_max² by a constant, so the minimiser is the library's; the components of t outside the
///     range (f_x, f_y of a 4DOF vehicle) are ignored.
/// @throws InputError for more than kCAllocatorMaxRotors rotors (the message names the limit),
/// sizes that do not match, non-finite data or invalid WLS parameters.
[[nodiscard]] CAllocatorFiles c_allocator(const Configuration& c, const AllocationMatrix& C, const VectorX& u_h,
                                          const CAllocatorOptions& options);

}  // namespace dodeca::io
