#pragma once
/// @file Fig. 18-style flight plots (motor inputs and attitude over time), drawn with cairo.

#include <string>

#include "dodeca/sim/simulator.hpp"

namespace dodeca::sim {

struct PlotOptions {
  int width_px = 900;
  int height_px = 620;
  std::string title;  ///< empty: "<scenario>"
};

/// Writes a two-panel figure in the manner of Fig. 18: top, the normalised motor input of every
/// rotor over time; bottom, roll, pitch and yaw (degrees) with the yaw reference dashed.
/// The format follows the extension: ".png" or ".svg". @throws InputError for another extension,
/// an empty result or a file that cannot be written (the message names the path).
void write_flight_plot(const SimResult& result, const std::string& path, const PlotOptions& opt = {});

/// Writes the recorded time series as CSV: t, x, y, z, x_ref, y_ref, z_ref, roll_deg, pitch_deg,
/// yaw_deg, yaw_ref_deg, saturated, u0 … u(n−1). @throws InputError if the file cannot be written.
void write_flight_csv(const SimResult& result, const std::string& path);

}  // namespace dodeca::sim
