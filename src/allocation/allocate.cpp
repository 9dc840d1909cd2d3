#include "dodeca/allocation/allocate.hpp"

#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

const char* to_string(Method m) noexcept {
  switch (m) {
    case Method::kPinv: return "pinv";
    case Method::kSphere: return "sphere";
    case Method::kEllipse: return "ellipse";
    case Method::kPower: return "power";
  }
  return "?";
}

Method method_from_string(const std::string& name) {
  if (name == "pinv") return Method::kPinv;
  if (name == "sphere") return Method::kSphere;
  if (name == "ellipse") return Method::kEllipse;
  if (name == "power") return Method::kPower;
  throw InputError("--method: expected pinv, sphere, ellipse or power, got '" + name + "'");
}

AllocationSummary allocate(const PreparedProblem& p, const AllocateOptions& o) {
  AllocationSummary out;
  out.method = o.method;
  out.sigma = o.sigma ? *o.sigma : default_command_covariance(p);
  (void)psd_pseudo_inverse(out.sigma, "Sigma");
  const Matrix6 Qs = (o.method == Method::kEllipse) ? ellipse_Qs(o.s) : Matrix6(Matrix6::Identity());
  switch (o.method) {
    case Method::kPinv:
      out.result.C = dynamics::pseudo_inverse(p.M_tt);
      out.result.status = SolveStatus::kOptimal;
      out.result.solver = "closed-form";
      out.result.solver_status = "Moore-Penrose inverse (SVD)";
      out.result.proper = dynamics::check_proper(p.M_tt, out.result.C);
      out.result.radius = ellipse_radius(p, out.result.C, Qs);
      out.result.s = 1.0 / out.result.radius;
      break;
    case Method::kSphere: out.result = largest_sphere(p, o.program); break;
    case Method::kEllipse: out.result = largest_ellipse(p, Qs, o.program); break;
    case Method::kPower: out.result = power_optimal(p, out.sigma, o.program); break;
  }
  out.radius = ellipse_radius(p, out.result.C, Qs);
  out.authority = authority(p, out.result.C);
  out.max_avg_power = max_avg_power(p, out.result.C, out.sigma);
  return out;
}

}  // namespace dodeca::allocation
