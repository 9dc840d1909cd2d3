// The recorded time series of a flight as CSV.
#include "dodeca/sim/flight_csv.hpp"

#include <fstream>

#include "dodeca/status.hpp"

namespace dodeca::sim {

void write_flight_csv(const SimResult& result, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw InputError("--csv: cannot write '" + path + "'");
  const int n = result.samples.empty() ? 0 : static_cast<int>(result.samples.front().u.size());
  f << "t,x,y,z,x_ref,y_ref,z_ref,roll_deg,pitch_deg,yaw_deg,yaw_ref_deg,saturated";
  for (int i = 0; i < n; ++i) f << ",u" << i;
  f << '\n';
  f.precision(9);
  for (const SimSample& s : result.samples) {
    f << s.t << ',' << s.x(0) << ',' << s.x(1) << ',' << s.x(2) << ',' << s.x_ref(0) << ',' << s.x_ref(1) << ','
      << s.x_ref(2) << ',' << s.rpy_deg(0) << ',' << s.rpy_deg(1) << ',' << s.rpy_deg(2) << ',' << s.yaw_ref_deg
      << ',' << (s.saturated ? 1 : 0);
    for (int i = 0; i < n; ++i) f << ',' << s.u(i);
    f << '\n';
  }
  if (!f) throw InputError("--csv: cannot write '" + path + "'");
}

}  // namespace dodeca::sim
