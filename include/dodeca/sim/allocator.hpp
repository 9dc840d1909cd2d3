#pragma once
/// @file The allocator interface the flight controller calls at every control step, and the
/// control-allocation-matrix implementation with a-posteriori scaling (Section III.A).
///
/// An allocator maps a commanded body wrench t (Definition III.1 layout) to motor inputs
/// u ∈ U_n (eq. 1). Implementations must not allocate on the heap in `allocate`.

#include <memory>
#include <string>

#include "dodeca/types.hpp"

namespace dodeca::sim {

/// Result flags of one allocation.
struct AllocationFlags {
  bool saturated = false;   ///< the command had to be scaled or clipped
  double torque_scale = 1.0;  ///< factor applied to the torque/lateral part (1 = none)
};

/// Real-time allocation interface of the simulator's controller.
class Allocator {
 public:
  virtual ~Allocator() = default;
  /// Motor inputs for the commanded wrench `t`; `u` must have size n. Returns what was done.
  virtual AllocationFlags allocate(const Wrench& t, VectorX& u) = 0;
  /// The allocation matrix C (n × 6) used for the linear part (for authority computations).
  [[nodiscard]] virtual const AllocationMatrix& matrix() const = 0;
  /// The hover input u^h the allocator is built around (M_tt u^h = t^h).
  [[nodiscard]] virtual const VectorX& hover_input() const = 0;
  /// A short name for reports ("pinv+scaling").
  [[nodiscard]] virtual std::string name() const = 0;
};

/// Control allocation matrix method with a-posteriori scaling (Section III.A):
/// u = u^h + C (t − t^h) with a proper allocation matrix C (Definition III.5). When u leaves U_n,
/// the part of the command beyond the vertical-thrust part is scaled back by the largest
/// λ ∈ [0, 1] that keeps u in bounds (thrust priority), then u is clipped.
/// With u^h = C t^h (the default) this is exactly u = C t.
class MatrixAllocator final : public Allocator {
 public:
  /// @param C allocation matrix (n × 6); @param u_h hover input (n); t_h hover wrench.
  /// @throws InputError on size mismatch or non-finite data, naming the argument.
  MatrixAllocator(AllocationMatrix C, VectorX u_h, Wrench t_h, double u_min, double u_max,
                  std::string name = "pinv+scaling");
  AllocationFlags allocate(const Wrench& t, VectorX& u) override;
  [[nodiscard]] const AllocationMatrix& matrix() const override { return C_; }
  [[nodiscard]] const VectorX& hover_input() const override { return u_h_; }
  [[nodiscard]] std::string name() const override { return name_; }

 private:
  AllocationMatrix C_;
  VectorX u_h_;
  Wrench t_h_;
  double u_min_, u_max_;
  std::string name_;
  VectorX base_, delta_;
};

/// Builds the pseudo-inverse allocator (C = M_tt⁺, dynamics::pseudo_inverse, Fact III.2)
/// around the hover input u^h. If `u_h` is empty, u^h = C t^h.
[[nodiscard]] std::unique_ptr<Allocator> make_pinv_allocator(const ActuationMatrix& M_tt, const Wrench& t_h,
                                                             double u_min, double u_max, VectorX u_h = {});

/// Options of the feasible-hover search used after a rotor failure.
struct HoverSearchOptions {
  int max_iterations = 20000;     ///< Dykstra sweeps
  double tolerance = 1e-9;        ///< ‖M u − t^h‖_∞ / ‖t^h‖_∞ and bound violation at convergence
  double margin_fraction = 0.02;  ///< smallest acceptable margin, fraction of (u_max − u_min)
  int margin_bisections = 12;     ///< bisection steps maximising the common margin
};

/// A hover input u with M u = t^h and u_min + m ≤ u ≤ u_max − m whose common margin m is as large
/// as bisection finds (≥ margin_fraction), each trial solved by Dykstra's alternating projections
/// between the affine set and the box. Returns false (and the last iterate) if no input with the
/// smallest margin exists (t^h not strictly inside T, Definition III.3).
[[nodiscard]] bool find_feasible_hover(const ActuationMatrix& M, const Wrench& t_h, double u_min, double u_max,
                                       VectorX& u, const HoverSearchOptions& opt = {});

}  // namespace dodeca::sim
