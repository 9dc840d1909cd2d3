#include "dodeca/structure/frame_export.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>
#include "dodeca/atomic_file.hpp"

namespace dodeca::structure {

namespace {

void check_cols(const MatrixX& m, int n, const char* name) {
  if (m.size() != 0 && (m.rows() != 3 || m.cols() != n))
    throw InputError(std::string("fields.") + name + ": expected 3 x " + std::to_string(n) + ", got " +
                     std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
}

void write_vector_array(std::ostream& os, const char* name, const MatrixX& m) {
  os << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Eigen::Index j = 0; j < m.cols(); ++j) os << "          " << m(0, j) << ' ' << m(1, j) << ' ' << m(2, j) << '\n';
  os << "        </DataArray>\n";
}

void write_file(const std::string& path, const std::string& text) {
  if (!write_file_atomically(path, text)) throw InputError("cannot write '" + path + "'");
}

}  // namespace

std::string vtu_string(const Frame& frame, const FrameFields& fields) {
  const int nj = frame.num_joints();
  const int nm = frame.num_members();
  check_cols(fields.displacement, nj, "displacement");
  check_cols(fields.rotation, nj, "rotation");
  check_cols(fields.force, nj, "force");
  if (fields.axial_load.size() != 0 && fields.axial_load.size() != nm)
    throw InputError("fields.axial_load: expected size " + std::to_string(nm) + ", got " +
                     std::to_string(fields.axial_load.size()));
  std::ostringstream os;
  os << std::setprecision(17);
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "  <UnstructuredGrid>\n"
     << "    <Piece NumberOfPoints=\"" << nj << "\" NumberOfCells=\"" << nm << "\">\n";
  os << "      <PointData>\n";
  if (fields.displacement.size() != 0) write_vector_array(os, "displacement", fields.displacement);
  if (fields.rotation.size() != 0) write_vector_array(os, "rotation", fields.rotation);
  if (fields.force.size() != 0) write_vector_array(os, "force", fields.force);
  os << "      </PointData>\n      <CellData>\n";
  if (fields.axial_load.size() != 0) {
    os << "        <DataArray type=\"Float64\" Name=\"axial_load\" format=\"ascii\">\n";
    for (int i = 0; i < nm; ++i) os << "          " << fields.axial_load[i] << '\n';
    os << "        </DataArray>\n";
  }
  if (static_cast<int>(frame.member_module.size()) == nm) {
    os << "        <DataArray type=\"Int32\" Name=\"module\" format=\"ascii\">\n";
    for (int i = 0; i < nm; ++i) os << "          " << frame.member_module[static_cast<std::size_t>(i)] << '\n';
    os << "        </DataArray>\n";
  }
  os << "      </CellData>\n      <Points>\n"
     << "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int j = 0; j < nj; ++j) {
    const Vector3 p = joint_m(frame, j);
    os << "          " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  os << "        </DataArray>\n      </Points>\n      <Cells>\n"
     << "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& m : frame.members) os << "          " << m[0] << ' ' << m[1] << '\n';
  os << "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int i = 0; i < nm; ++i) os << "          " << 2 * (i + 1) << '\n';
  os << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int i = 0; i < nm; ++i) os << "          3\n";  // VTK_LINE
  os << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return os.str();
}

void write_vtu(const std::string& path, const Frame& frame, const FrameFields& fields) {
  write_file(path, vtu_string(frame, fields));
}

std::string frame3dd_string(const Frame& frame, const BeamSection& section, const VectorX& load, int fixed_joint,
                            const std::string& title) {
  const int nj = frame.num_joints();
  if (fixed_joint < 0 || fixed_joint >= nj)
    throw InputError("frame3dd: fixed_joint " + std::to_string(fixed_joint) + " out of range [0, " +
                     std::to_string(nj - 1) + "]");
  if (load.size() != 0 && load.size() != 6 * nj)
    throw InputError("frame3dd: load: expected size " + std::to_string(6 * nj) + " or 0, got " +
                     std::to_string(load.size()));
  std::ostringstream os;
  os << std::setprecision(12);
  os << title << " (dodeca structure export; units N, m, kg)\n\n";
  os << "% node data ...\n" << nj << "\t% number of nodes\n%.node x y z r\n%  m m m m\n";
  for (int j = 0; j < nj; ++j) {
    const Vector3 p = joint_m(frame, j);
    os << j + 1 << '\t' << p.x() << '\t' << p.y() << '\t' << p.z() << "\t0\n";
  }
  os << "\n1\t% number of nodes with reactions\n%.n x y z xx yy zz  1=fixed, 0=free\n"
     << fixed_joint + 1 << "\t1 1 1 1 1 1\n\n";
  os << "% frame element data ...\n" << frame.num_members() << "\t% number of frame elements\n"
     << "%.e n1 n2 Ax Asy Asz Jxx Iyy Izz E G roll density\n";
  for (int i = 0; i < frame.num_members(); ++i) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    os << i + 1 << '\t' << m[0] + 1 << '\t' << m[1] + 1 << '\t' << section.area_m2 << '\t' << section.area_m2 / 2
       << '\t' << section.area_m2 / 2 << '\t' << section.torsion_m4 << '\t' << section.moment_y_m4 << '\t'
       << section.moment_z_m4 << '\t' << section.youngs_modulus_pa << '\t' << section.shear_modulus_pa << "\t0\t"
       << section.density_kg_m3 << '\n';
  }
  os << "\n0\t% 1: include shear deformation\n0\t% 1: include geometric stiffness\n"
     << "10.0\t% exaggerate static mesh deformations\n1.0\t% zoom scale for 3D plotting\n"
     << "-1\t% x-axis increment for internal forces (-1: skip)\n\n"
     << "1\t% number of static load cases\n% Begin Static Load Case 1 of 1\n"
     << "0 0 0\t% gravitational acceleration for self-weight loading (global)\n\n";
  std::vector<int> loaded;
  for (int j = 0; j < nj && load.size() != 0; ++j)
    if (load.segment<6>(6 * j).squaredNorm() > 0.0) loaded.push_back(j);
  os << loaded.size() << "\t% number of loaded nodes\n%.n Fx Fy Fz Mxx Myy Mzz\n";
  for (int j : loaded) {
    os << j + 1;
    for (int k = 0; k < 6; ++k) os << '\t' << load[6 * j + k];
    os << '\n';
  }
  os << "0\t% number of uniform loads\n0\t% number of trapezoidal loads\n"
     << "0\t% number of internal concentrated loads\n0\t% number of temperature loads\n"
     << "0\t% number of nodes with prescribed displacements\n% End Static Load Case 1 of 1\n\n"
     << "0\t% number of desired dynamic modes of vibration\n";
  return os.str();
}

void write_frame3dd(const std::string& path, const Frame& frame, const BeamSection& section, const VectorX& load,
                    int fixed_joint, const std::string& title) {
  write_file(path, frame3dd_string(frame, section, load, fixed_joint, title));
}

}  // namespace dodeca::structure
