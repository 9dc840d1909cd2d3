#pragma once
/// @file (internal) CSDP back-end: minimise s s.t. P D = I, ‖L d_jᵀ‖ ≤ margin_j s, W = Lᵀ L.
#include "row_program.hpp"

namespace dodeca::allocation::detail {

/// Solves the SOCP form of Program III.3 with CSDP. `tau` of the result is s (not s²).
RowSolution solve_csdp_socp(const Eigen::MatrixXd& P, const Eigen::MatrixXd& W, const Eigen::VectorXd& margin,
                            const ProgramOptions& options);

}  // namespace dodeca::allocation::detail
