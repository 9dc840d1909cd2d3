#include "dodeca/allocation/sweep.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dodeca/atomic_file.hpp"
#include "dodeca/allocation/power.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/status.hpp"

namespace dodeca::allocation {

std::string SweepOptions::validate() const {
  std::ostringstream m;
  if (points < 2) m << "sweep points: must be >= 2, got " << points;
  else if (!(s_min > 0.0) || !(s_max > s_min)) m << "sweep s range: need 0 < s_min < s_max, got " << s_min << ", " << s_max;
  for (double s : set_s)
    if (!(s > 0.0)) m << "sweep set_s: must be > 0, got " << s;
  return m.str();
}

namespace {

/// Projections of a point cloud (r-dim range coordinates → 6-D deviations) on thrust and torque.
ReachableProjection project(const std::string& label, const Eigen::MatrixXd& dev6) {
  ReachableProjection rp;
  rp.label = label;
  rp.thrust_points = dev6.topRows(3);
  rp.torque_points = dev6.bottomRows(3);
  if (dev6.cols() <= 3) return rp;  // too few points for a solid: nothing to draw
  try {
    rp.thrust_hull = convex_hull(rp.thrust_points);
    rp.torque_hull = convex_hull(rp.torque_points);
    rp.valid = true;
  } catch (const SolverError&) {
    rp.valid = false;  // flat projection (e.g. a 4DOF vehicle's lateral thrust): nothing to draw
  }
  return rp;
}

}  // namespace

SweepData allocation_sweep(const PreparedProblem& p, const SweepOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError(why);
  SweepData d;
  const Matrix6 Sigma = o.sigma ? *o.sigma : default_command_covariance(p);
  for (int k = 0; k < o.points; ++k) {
    const double s = o.s_min * std::pow(o.s_max / o.s_min, static_cast<double>(k) / (o.points - 1));
    const ProgramResult r = largest_ellipse(p, ellipse_Qs(s), o.program);
    SweepPoint pt;
    pt.s = s;
    pt.status = r.status;
    pt.authority = authority(p, r.C);
    pt.max_avg_power = max_avg_power(p, r.C, Sigma);
    pt.radius = r.radius;
    d.points.push_back(pt);
  }
  const AllocationMatrix Cp = dynamics::pseudo_inverse(p.M_tt);
  d.pinv_power = max_avg_power(p, Cp, Sigma);
  d.pinv_authority = authority(p, Cp);
  const ProgramResult pw = power_optimal(p, Sigma, o.program);
  d.power_status = pw.status;
  d.power_optimal_power = pw.s;
  d.global = global_authority(p);
  // Fig. 10: T_C ∩ (t^h + range) = {t^h + K y : u^h + C K y ∈ box}, vertices by polar duality.
  for (double s : o.set_s) {
    const ProgramResult r = largest_ellipse(p, ellipse_Qs(s), o.program);
    const Eigen::MatrixXd CK = r.C * p.K;
    Eigen::MatrixXd A(2 * p.n(), p.rank);
    A << CK, -CK;
    Eigen::VectorXd b(2 * p.n());
    b << (p.u_max - p.u_h.array()).matrix(), (p.u_h.array() - p.u_min).matrix();
    std::ostringstream label;
    label << "C_s, s = " << s;
    try {
      const Eigen::MatrixXd Y = polytope_vertices(A, b);
      d.sets.push_back(project(label.str(), p.K * Y));
    } catch (const SolverError&) {  // a flat set: nothing to draw
      ReachableProjection rp;
      rp.label = label.str();
      d.sets.push_back(rp);
    }
  }
  if (p.n() <= o.max_corner_modules) {
    const int n = p.n();
    Eigen::MatrixXd pts(6, 1 << n);
    for (int mask = 0; mask < (1 << n); ++mask) {
      Eigen::VectorXd u(n);
      for (int i = 0; i < n; ++i) u(i) = (mask >> i & 1) ? p.u_max : p.u_min;
      pts.col(mask) = p.M_tt * u - p.t_h;
    }
    d.sets.push_back(project("T (global)", pts));
  }
  return d;
}

void write_sweep(const SweepData& d, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--sweep: cannot create folder '" + dir.string() + "': " + ec.message());
  // Each file is composed in memory and written whole (AtomicFile), so none is ever half-written.
  auto save = [&](const std::string& name, const std::ostringstream& f) {
    if (!write_file_atomically(dir / name, f.str()))
      throw InputError("--sweep: cannot write '" + (dir / name).string() + "'");
  };
  const auto& names = subspace_names();
  {
    std::ostringstream f;
    f << "s";
    for (const char* n : names) f << "," << n;
    f << ",radius,status\n";
    f.precision(10);
    for (const auto& pt : d.points) {
      f << pt.s;
      for (double v : pt.authority.radius) f << "," << v;
      f << "," << pt.radius << "," << to_string(pt.status) << "\n";
    }
    save("fig8_authority.csv", f);
  }
  {
    std::ostringstream f;
    f.precision(10);
    f << "s,max_avg_power_Cs,max_avg_power_pinv,max_avg_power_program_iii4\n";
    for (const auto& pt : d.points) f << pt.s << "," << pt.max_avg_power << "," << d.pinv_power << "," << d.power_optimal_power << "\n";
    save("fig9_power.csv", f);
  }
  nlohmann::json sets = nlohmann::json::array();
  for (const auto& s : d.sets) {
    auto pts = [](const Eigen::MatrixXd& m, const std::vector<int>& idx) {
      nlohmann::json a = nlohmann::json::array();
      for (int i : idx) a.push_back({m(0, i), m(1, i), m(2, i)});
      return a;
    };
    nlohmann::json e = {{"label", s.label}, {"valid", s.valid}};
    if (s.valid) {
      e["thrust_vertices"] = pts(s.thrust_points, s.thrust_hull.vertices);
      e["torque_vertices"] = pts(s.torque_points, s.torque_hull.vertices);
      e["thrust_facets"] = s.thrust_hull.facet_vertices;
      e["torque_facets"] = s.torque_hull.facet_vertices;
      e["thrust_volume"] = s.thrust_hull.volume;
      e["torque_volume"] = s.torque_hull.volume;
    }
    sets.push_back(e);
  }
  {
    std::ostringstream f;
    f << nlohmann::json({{"units", {{"thrust", "N"}, {"torque", "N m"}}},
                         {"note", "points relative to t^h; facets index the points arrays of the hull input"},
                         {"sets", sets}})
             .dump(1);
    save("fig10_sets.json", f);
  }
}

}  // namespace dodeca::allocation
