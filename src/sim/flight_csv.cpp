// The recorded time series of a flight as CSV.
#include "dodeca/sim/flight_csv.hpp"

#include "dodeca/status.hpp"

namespace dodeca::sim {

FlightCsvWriter::FlightCsvWriter(const std::string& path) : path_(path), file_(std::make_unique<AtomicFile>(path)) {
  if (!file_->ok()) throw InputError("--csv: cannot write '" + path + "'");
  file_->stream().precision(9);
}

void FlightCsvWriter::header(int inputs) {
  std::ostream& f = file_->stream();
  f << "t,x,y,z,x_ref,y_ref,z_ref,roll_deg,pitch_deg,yaw_deg,yaw_ref_deg,saturated";
  for (int i = 0; i < inputs; ++i) f << ",u" << i;
  f << '\n';
  inputs_ = inputs;
}

void FlightCsvWriter::add(const SimSample& s) {
  if (inputs_ < 0) header(static_cast<int>(s.u.size()));
  std::ostream& f = file_->stream();
  f << s.t << ',' << s.x(0) << ',' << s.x(1) << ',' << s.x(2) << ',' << s.x_ref(0) << ',' << s.x_ref(1) << ','
    << s.x_ref(2) << ',' << s.rpy_deg(0) << ',' << s.rpy_deg(1) << ',' << s.rpy_deg(2) << ',' << s.yaw_ref_deg << ','
    << (s.saturated ? 1 : 0);
  for (int i = 0; i < inputs_ && i < s.u.size(); ++i) f << ',' << s.u(i);
  f << '\n';
}

void FlightCsvWriter::commit() {
  if (inputs_ < 0) header(0);
  if (!file_->commit()) throw InputError("--csv: cannot write '" + path_ + "'");
}

void write_flight_csv(const SimResult& result, const std::string& path) {
  FlightCsvWriter w(path);
  for (const SimSample& s : result.samples) w.add(s);
  w.commit();
}

}  // namespace dodeca::sim
