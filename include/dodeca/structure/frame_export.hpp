#pragma once
/// @file Frame exports: VTK XML UnstructuredGrid (.vtu, ASCII) for ParaView, and Frame3DD (.3dd)
/// input files for cross-checking with an independent frame-analysis program.

#include <string>

#include "dodeca/structure/indicators.hpp"

namespace dodeca::structure {

/// Optional per-joint and per-member data written with the frame.
struct FrameFields {
  MatrixX displacement;  ///< 3 × n^jt joint translations (m), or empty
  MatrixX rotation;      ///< 3 × n^jt joint rotations (rad), or empty
  VectorX axial_load;    ///< n^mb member axial loads (N, tension positive), or empty
  MatrixX force;         ///< 3 × n^jt applied joint forces (N), or empty
};

/// Writes the frame as an ASCII VTK XML UnstructuredGrid: points = joints (metres), one VTK_LINE
/// cell per member; point data "displacement", "rotation", "force" (3 components), cell data
/// "axial_load" and "module" (Int32), when given. @throws InputError for wrong field sizes or if
/// the file cannot be written (the message names the path).
void write_vtu(const std::string& path, const Frame& frame, const FrameFields& fields = {});

/// The VTU document as a string (same content as write_vtu).
[[nodiscard]] std::string vtu_string(const Frame& frame, const FrameFields& fields = {});

/// Frame3DD input (.3dd, format of Frame3DD 2010+): nodes in metres, the joint `fixed_joint` fully
/// restrained (the free-floating frame needs supports in Frame3DD; member forces of a balanced load
/// do not depend on which joint is fixed), elements with the section's A, A/2 shear areas,
/// J, I_y, I_z, E, G, density; shear deformation off (Euler–Bernoulli), geometric stiffness off;
/// one static load case with the joint loads `load` (6n^jt, N and N m; empty = none).
[[nodiscard]] std::string frame3dd_string(const Frame& frame, const BeamSection& section, const VectorX& load,
                                          int fixed_joint, const std::string& title);

/// Writes frame3dd_string to `path`. @throws InputError if the file cannot be written.
void write_frame3dd(const std::string& path, const Frame& frame, const BeamSection& section, const VectorX& load,
                    int fixed_joint, const std::string& title);

}  // namespace dodeca::structure
