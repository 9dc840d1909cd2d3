#pragma once
/// @file The recorded time series of a simulation as CSV (the pictures: render/flight_plots.hpp).

#include <memory>
#include <string>

#include "dodeca/atomic_file.hpp"
#include "dodeca/sim/simulator.hpp"

namespace dodeca::sim {

/// Streams samples to a CSV file as a run takes them (SimOptions::on_sample), so that a long run
/// needs no memory for its series: t, x, y, z, x_ref, y_ref, z_ref, roll_deg, pitch_deg, yaw_deg,
/// yaw_ref_deg, saturated, u0 … u(n−1). The file appears (atomically) at commit().
class FlightCsvWriter {
 public:
  /// @throws InputError "--csv: cannot write '<path>'" if the folder is missing or not writable.
  explicit FlightCsvWriter(const std::string& path);
  void add(const SimSample& s);
  /// @throws InputError if a write failed.
  void commit();

 private:
  void header(int inputs);
  std::string path_;
  std::unique_ptr<AtomicFile> file_;
  int inputs_ = -1;  ///< columns u0 … written in the header (−1: no header yet)
};

/// Writes the recorded time series (SimResult::samples) as CSV. @throws InputError if the file
/// cannot be written.
void write_flight_csv(const SimResult& result, const std::string& path);

}  // namespace dodeca::sim
