#pragma once
/// @file v = K⁺P for the free-floating frame (eqs. 21–23) by a sparse factorisation, never a dense
/// pseudo-inverse.
///
/// Method. Let B (6n × 6, orthonormal) span null(K) (the rigid-body modes, eq. 21) and Π = B Bᵀ.
/// Pin the six DOFs S of one joint p (all of its s and r) and factorise the reduced matrix K_rr
/// (rows/columns of the other DOFs) by a sparse Cholesky factorisation. For any P:
///   1. P̃ = (I − Π) P                       (the balanced part of P, eq. 22; P̃ = P if P is balanced)
///   2. u_S = 0, u_r = K_rr⁻¹ P̃_r
///   3. v = (I − Π) u.
/// Claim: v = K⁺P exactly (K⁺ the Moore–Penrose pseudo-inverse).
/// Proof. (a) K_rr is positive definite: if K_rr x_r = 0 with x_S = 0 then xᵀKx = 0, so x ∈ null(K)
/// = range(B), x = Bc; the rows of B at one joint form [I, −[d]×; 0, I] (before
/// orthonormalisation, which only mixes columns), which is invertible, so x_S = 0 forces c = 0.
/// (b) Ku = P̃: the r-rows hold by construction; the residual ρ = Ku − P̃ is zero outside S and
/// satisfies Bᵀρ = BᵀKu − BᵀP̃ = 0 − 0 (K B = 0, P̃ ⊥ range(B)); so B_Sᵀ ρ_S = 0 with B_S the
/// invertible 6 × 6 block of B at the pinned joint, hence ρ_S = 0. (c) v − u ∈ range(B) = null(K),
/// so Kv = P̃ and v ⊥ null(K), i.e. v ∈ range(K). The unique such v is K⁺P̃ = K⁺P (K⁺ vanishes on
/// null(K)). ∎
/// The pinned joint is the one nearest the centroid (a well-conditioned, central "support").

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dodeca/cancel.hpp"
#include "dodeca/status.hpp"
#include "dodeca/structure/stiffness.hpp"

namespace dodeca::structure {

/// Sparse factorisation back-end.
enum class SparseBackend {
  kCholmod,      ///< CHOLMOD supernodal/simplicial Cholesky (SuiteSparse), METIS/AMD ordering
  kEigenLdlt,    ///< Eigen::SimplicialLDLT with AMD ordering (independent second route)
};

[[nodiscard]] const char* to_string(SparseBackend b) noexcept;

/// Options of the K⁺ solver.
struct ComplianceOptions {
  SparseBackend backend = SparseBackend::kCholmod;
  /// A reduced stiffness whose reciprocal condition estimate (min/max pivot of the factor) is
  /// below this is reported as a mechanism. Realistic frames are above 1e-10.
  double mechanism_rcond = 1e-13;
  /// Pinned joint; -1 = the joint nearest the centroid.
  int pin_joint = -1;
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Factorisation of K for K⁺P products (see the file comment). Move-only.
class CompliancePseudoInverse {
 public:
  /// Factorises. Never throws for numerical outcomes: check status() (kInfeasible = mechanism,
  /// with message()). @throws InputError for wrong sizes or invalid options.
  CompliancePseudoInverse(const SparseMatrix& K, const MatrixX& rigid_modes, const ComplianceOptions& options = {});
  ~CompliancePseudoInverse();
  CompliancePseudoInverse(CompliancePseudoInverse&&) noexcept;
  CompliancePseudoInverse& operator=(CompliancePseudoInverse&&) noexcept;
  CompliancePseudoInverse(const CompliancePseudoInverse&) = delete;
  CompliancePseudoInverse& operator=(const CompliancePseudoInverse&) = delete;

  /// kOptimal when factorised, kInfeasible for a mechanism (not positive definite after pinning).
  [[nodiscard]] SolveStatus status() const noexcept { return status_; }
  [[nodiscard]] const std::string& message() const noexcept { return message_; }
  [[nodiscard]] bool ok() const noexcept { return status_ == SolveStatus::kOptimal; }
  /// Reciprocal condition estimate of the reduced factor (min/max pivot ratio).
  [[nodiscard]] double rcond() const noexcept { return rcond_; }
  /// Number of non-zeros of the factor (memory indicator).
  [[nodiscard]] long factor_nonzeros() const noexcept { return factor_nnz_; }
  /// Whether the factor is CHOLMOD's supernodal LLᵀ (chosen by CHOLMOD for all but small frames);
  /// translation_norms2 then uses the sparse-right-hand-side solver.
  [[nodiscard]] bool supernodal() const noexcept;
  [[nodiscard]] int size() const noexcept { return n_; }
  [[nodiscard]] int pinned_joint() const noexcept { return pin_; }

  /// K⁺P for every column of P (6n × k). @throws std::logic_error if !ok(), InputError on size.
  [[nodiscard]] MatrixX apply(const MatrixX& P) const;
  /// The orthogonal projection (I − Π) P on range(K) (the balanced part of a load, eq. 22).
  [[nodiscard]] MatrixX project(const MatrixX& P) const;

  /// ‖M^tr K⁺ l‖² (eq. 27) for the balanced loads l = columns `ids` of `loads` (6n × m sparse,
  /// Bᵀ l = 0, so step 1 is the identity), solved `block` right-hand sides at a time on `threads`
  /// threads (the factor is shared read-only): with a supernodal factor by the sparse-right-hand-
  /// side solver (forward solve over the supernodes the loads reach), else by cholmod_solve2.
  /// Entry q of the result belongs to ids[q]. `progress`, if set, is called from the calling
  /// thread with (columns done, total) about every 0.2 s. Once
  /// `cancel` is requested no new block is started: the entries not solved are −1.
  /// @throws std::logic_error if !ok(), InputError on size, SolverError if a solve fails.
  [[nodiscard]] VectorX translation_norms2(const SparseMatrix& loads, const std::vector<int>& ids, int block,
                                           int threads,
                                           const std::function<void(std::uint64_t, std::uint64_t)>& progress = {},
                                           const CancelToken& cancel = CancelToken()) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  MatrixX B_;
  std::vector<int> reduced_of_;  ///< global DOF -> reduced index, -1 if pinned
  std::vector<int> global_of_;   ///< reduced index -> global DOF
  int n_ = 0;
  int pin_ = 0;
  SolveStatus status_ = SolveStatus::kFailure;
  std::string message_;
  double rcond_ = 0.0;
  long factor_nnz_ = 0;
};

}  // namespace dodeca::structure
