#pragma once
/// @file Beyond the paper: modal analysis of the free frame. K φ = ω² M φ with the consistent beam
/// mass matrix plus each module's remaining mass (its mass minus its members' mass, ≥ 0) lumped in
/// 20 equal shares at its vertex joints. Lowest elastic modes by Spectra's shift-invert Lanczos
/// (SymGEigsShiftSolver) around a negative shift, the 6 rigid modes (ω ≈ 0) discarded.

#include <string>

#include "dodeca/structure/indicators.hpp"

namespace dodeca::structure {

struct ModalOptions {
  int num_modes = 6;  ///< elastic modes wanted
  /// Rotor speed at u = 1 in rev/s, for the comparison with the hover rotor frequency. Estimate for
  /// the 39.3 cm prototype propeller: k_th = C_T ρ n² D⁴ with C_T ≈ 0.1, ρ = 1.225 kg/m³ gives
  /// n ≈ 138 rev/s at 55.6 N (documented estimate, not a measured value).
  double rotor_rev_per_s_at_u1 = 138.0;
  /// Eigenvalues below this fraction of the first elastic one's scale (ω² < rigid_fraction · λ_ref)
  /// are rigid-body modes. λ_ref = the largest eigenvalue returned.
  double rigid_fraction = 1e-8;
  /// Shift σ = −shift_fraction · mean(diag K)/mean(diag M) (below 0, so K − σM is PD).
  double shift_fraction = 1e-3;
  /// Relative tolerance of the Ritz values.
  double lanczos_tolerance = 1e-10;
  [[nodiscard]] std::string validate() const;
};

struct ModalResult {
  SolveStatus status = SolveStatus::kFailure;
  std::string message;
  VectorX frequencies_hz;        ///< lowest elastic natural frequencies, ascending
  MatrixX modes;                 ///< 6n^jt × num_modes, M-normalised
  double total_mass_kg = 0.0;    ///< 1ᵀ M 1 along x (consistent + lumped)
  double hover_rotor_hz = 0.0;   ///< rotor rotation frequency at the mean hover input
};

/// Modal analysis of any frame with extra lumped joint masses (size n^jt or empty); hover_rotor_hz
/// is left 0. @throws InputError for invalid options or sizes.
[[nodiscard]] ModalResult modal_analysis_frame(const FrameAnalysis& fa, const VectorX& joint_masses_kg,
                                               const ModalOptions& options = {});

/// Modal analysis of a configuration's frame, with the hover rotor frequency.
/// @throws InputError for invalid options.
[[nodiscard]] ModalResult modal_analysis(const Configuration& config, const FrameAnalysis& fa,
                                         const ModalOptions& options = {});

}  // namespace dodeca::structure
