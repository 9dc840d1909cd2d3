#pragma once
/// @file Fig. 18-style flight plots (motor inputs and attitude over time) of a simulation result,
/// drawn with cairo.

#include <string>

#include "dodeca/sim/simulator.hpp"

namespace dodeca::render {

/// Size and title of a flight plot.
struct FlightPlotOptions {
  int width_px = 900;
  int height_px = 620;
  std::string title;  ///< empty: "<scenario>"
};

/// Writes a two-panel figure in the manner of Fig. 18: top, the normalised motor input of every
/// rotor over time; bottom, roll, pitch and yaw (degrees) with the yaw reference dashed.
/// The format follows the extension: ".png" or ".svg". @throws InputError for another extension,
/// an empty result or a file that cannot be written (the message names the path).
void write_flight_plot(const sim::SimResult& result, const std::string& path, const FlightPlotOptions& opt = {});

}  // namespace dodeca::render
