#pragma once
/// @file The recorded time series of a simulation as CSV (the pictures: render/flight_plots.hpp).

#include <string>

#include "dodeca/sim/simulator.hpp"

namespace dodeca::sim {

/// Writes the recorded time series as CSV: t, x, y, z, x_ref, y_ref, z_ref, roll_deg, pitch_deg,
/// yaw_deg, yaw_ref_deg, saturated, u0 … u(n−1). @throws InputError if the file cannot be written.
void write_flight_csv(const SimResult& result, const std::string& path);

}  // namespace dodeca::sim
