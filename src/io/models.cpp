#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/io/exports.hpp"
#include "dodeca/io/simulator_parts.hpp"
#include "xml_number.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/status.hpp"

namespace dodeca::io {
namespace {

/// Frame tube width drawn in glTF (the prototype's 10 mm tubes), m.
constexpr double kTubeWidth = 0.010;
/// Segments of a rotor disc in glTF.
constexpr int kDiscSegments = 32;

using xml::num;

std::string base64(const std::vector<unsigned char>& data) {
  static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < data.size(); i += 3) {
    const unsigned v = (static_cast<unsigned>(data[i]) << 16) |
                       (i + 1 < data.size() ? static_cast<unsigned>(data[i + 1]) << 8 : 0u) |
                       (i + 2 < data.size() ? static_cast<unsigned>(data[i + 2]) : 0u);
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += i + 1 < data.size() ? kTable[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? kTable[v & 63] : '=';
  }
  return out;
}

struct MeshBuilder {
  std::vector<float> positions;  // glTF frame (Y-up)
  std::vector<std::uint32_t> indices;
  std::uint32_t add(const Vector3& p_B) {
    positions.push_back(static_cast<float>(p_B.x()));
    positions.push_back(static_cast<float>(p_B.z()));
    positions.push_back(static_cast<float>(-p_B.y()));
    return static_cast<std::uint32_t>(positions.size() / 3 - 1);
  }
  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    indices.push_back(a);
    indices.push_back(b);
    indices.push_back(c);
  }
  /// A square tube of width w from a to b (4 side faces, both windings: viewable from anywhere).
  void tube(const Vector3& a, const Vector3& b, double w) {
    const Vector3 d = (b - a).normalized();
    Vector3 e1 = d.unitOrthogonal() * (0.5 * w);
    Vector3 e2 = d.cross(e1);
    const Vector3 off[4] = {e1 + e2, e1 - e2, -e1 - e2, -e1 + e2};
    std::uint32_t ia[4], ib[4];
    for (int k = 0; k < 4; ++k) {
      ia[k] = add(a + off[k]);
      ib[k] = add(b + off[k]);
    }
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4;
      tri(ia[k], ia[l], ib[l]);
      tri(ia[k], ib[l], ib[k]);
    }
  }
  /// A disc of radius r centred at c with normal n (fan, double-sided).
  void disc(const Vector3& c, const Vector3& n, double r) {
    const Matrix3 R = rotor_frame(n);
    const std::uint32_t centre = add(c);
    std::vector<std::uint32_t> ring;
    for (int k = 0; k < kDiscSegments; ++k) {
      const double a = 2.0 * M_PI * k / kDiscSegments;
      ring.push_back(add(c + R * Vector3(r * std::cos(a), r * std::sin(a), 0.0)));
    }
    for (int k = 0; k < kDiscSegments; ++k) {
      const std::uint32_t p = ring[static_cast<std::size_t>(k)], q = ring[static_cast<std::size_t>((k + 1) % kDiscSegments)];
      tri(centre, p, q);
      tri(centre, q, p);
    }
  }
};

}  // namespace

std::string urdf(const Configuration& c) {
  const SpinningRotorSplit split = spinning_rotor_split(c);
  const PrincipalInertia J = principal_inertia(split.frame_inertia_kgm2);
  const Vector3& Jd = split.propeller.principal_inertia_kgm2;
  const double a = c.params().inradius_m;
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<!-- Dodecacopter configuration '" << xml::comment_text(c.name()) << "' (dodeca export --format urdf):\n"
    << "     base_link at the centre of mass carries the frames (a sphere of the frame inradius per module);\n"
    << "     rotor_i is module i's propeller on a continuous joint about its rotor direction (positive\n"
    << "     velocity = the rotor's spin). base_link + the propellers = the vehicle's mass and inertia.\n"
    << "     Body frame x forward, y left, z up; metres. -->\n"
    << "<robot name=\"" << xml::escape(c.name()) << "\">\n"
    << "  <material name=\"frame\"><color rgba=\"0.3 0.3 0.3 1\"/></material>\n"
    << "  <material name=\"rotor_cw\"><color rgba=\"0.85 0.2 0.2 0.6\"/></material>\n"
    << "  <material name=\"rotor_ccw\"><color rgba=\"0.2 0.35 0.85 0.6\"/></material>\n"
    << "  <link name=\"base_link\">\n"
    << "    <inertial><origin xyz=\"0 0 0\" rpy=\"" << xml::vec(fixed_axis_rpy(J.frame)) << "\"/><mass value=\""
    << num(split.frame_mass_kg) << "\"/><inertia ixx=\"" << num(J.moments.x()) << "\" ixy=\"0\" ixz=\"0\" iyy=\""
    << num(J.moments.y()) << "\" iyz=\"0\" izz=\"" << num(J.moments.z()) << "\"/></inertial>\n";
  for (int i = 0; i < c.size(); ++i) {
    const std::string origin = "<origin xyz=\"" + xml::vec(c.position_m(i)) + "\" rpy=\"0 0 0\"/>";
    s << "    <visual name=\"module_" << i << "\">" << origin << "<geometry><sphere radius=\"" << num(a)
      << "\"/></geometry><material name=\"frame\"/></visual>\n"
      << "    <collision name=\"module_" << i << "_collision\">" << origin << "<geometry><sphere radius=\"" << num(a)
      << "\"/></geometry></collision>\n";
  }
  s << "  </link>\n";
  for (int i = 0; i < c.size(); ++i) {
    const std::string r = "rotor_" + std::to_string(i);
    s << "  <link name=\"" << r << "\">\n"
      << "    <inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"" << num(split.propeller.mass_kg)
      << "\"/><inertia ixx=\"" << num(Jd.x()) << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << num(Jd.y()) << "\" iyz=\"0\" izz=\""
      << num(Jd.z()) << "\"/></inertial>\n"
      << "    <visual><geometry><cylinder radius=\"" << num(kPropellerRadius) << "\" length=\""
      << num(kPropellerDiscThickness) << "\"/></geometry><material name=\""
      << (c.spin(i) > 0 ? "rotor_cw" : "rotor_ccw") << "\"/></visual>\n"
      << "  </link>\n"
      // Joint frame z = η_i. A CW rotor (ε = +1, seen from above the disc) turns about −η.
      << "  <joint name=\"" << r << "_spin\" type=\"continuous\"><parent link=\"base_link\"/><child link=\"" << r
      << "\"/><origin xyz=\"" << xml::vec(c.position_m(i)) << "\" rpy=\"" << xml::vec(fixed_axis_rpy(rotor_frame(c.rotor(i))))
      << "\"/><axis xyz=\"0 0 " << (c.spin(i) > 0 ? "-1" : "1") << "\"/></joint>\n";
  }
  s << "</robot>\n";
  return s.str();
}

UrdfSummary parse_urdf(const std::string& xml) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw InputError("urdf: liburdfdom could not parse the document");
  UrdfSummary s;
  s.name = model->getName();
  s.links = static_cast<int>(model->links_.size());
  s.joints = static_cast<int>(model->joints_.size());
  for (const auto& [name, j] : model->joints_)
    if (j->type == urdf::Joint::CONTINUOUS) ++s.continuous_joints;
  for (const auto& [name, l] : model->links_)
    if (l->inertial) s.total_mass_kg += l->inertial->mass;
  return s;
}

std::string gltf(const Configuration& c) {
  const auto& D = geometry::dodecahedron();
  const double a = c.params().inradius_m;
  MeshBuilder frame, cw, ccw;
  for (int i = 0; i < c.size(); ++i) {
    const Vector3 p = c.position_m(i);
    for (const auto& e : D.edges)
      frame.tube(p + a * D.vertices[static_cast<std::size_t>(e[0])], p + a * D.vertices[static_cast<std::size_t>(e[1])],
                 kTubeWidth);
    (c.spin(i) > 0 ? cw : ccw).disc(p, c.rotor(i), kPropellerRadius);
  }
  std::vector<unsigned char> buffer;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array(),
                 primitives = nlohmann::json::array();
  const MeshBuilder* parts[3] = {&frame, &cw, &ccw};
  for (int k = 0; k < 3; ++k) {
    const MeshBuilder& m = *parts[k];
    if (m.indices.empty()) continue;
    auto append = [&](const void* data, std::size_t bytes, int target) {
      while (buffer.size() % 4 != 0) buffer.push_back(0);
      const std::size_t off = buffer.size();
      buffer.resize(off + bytes);
      std::memcpy(buffer.data() + off, data, bytes);
      views.push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}, {"target", target}});
      return static_cast<int>(views.size() - 1);
    };
    const int vp = append(m.positions.data(), m.positions.size() * sizeof(float), 34962);
    const int vi = append(m.indices.data(), m.indices.size() * sizeof(std::uint32_t), 34963);
    std::array<double, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < m.positions.size(); ++j) {
      lo[j % 3] = std::min(lo[j % 3], static_cast<double>(m.positions[j]));
      hi[j % 3] = std::max(hi[j % 3], static_cast<double>(m.positions[j]));
    }
    accessors.push_back({{"bufferView", vp}, {"componentType", 5126}, {"count", m.positions.size() / 3},
                         {"type", "VEC3"}, {"min", lo}, {"max", hi}});
    accessors.push_back({{"bufferView", vi}, {"componentType", 5125}, {"count", m.indices.size()}, {"type", "SCALAR"}});
    primitives.push_back({{"attributes", {{"POSITION", accessors.size() - 2}}},
                          {"indices", accessors.size() - 1},
                          {"material", k},
                          {"mode", 4}});
  }
  auto material = [](const char* name, double r, double gg, double b, double alpha) {
    nlohmann::json m = {{"name", name},
                        {"doubleSided", true},
                        {"pbrMetallicRoughness",
                         {{"baseColorFactor", {r, gg, b, alpha}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.8}}}};
    if (alpha < 1.0) m["alphaMode"] = "BLEND";
    return m;
  };
  nlohmann::json j = {
      {"asset", {{"version", "2.0"}, {"generator", "dodeca export --format gltf"}}},
      {"scene", 0},
      {"scenes", {{{"name", c.name()}, {"nodes", {0}}}}},
      {"nodes", {{{"name", c.name()}, {"mesh", 0}}}},
      {"meshes", {{{"name", c.name() + " frames and rotors"}, {"primitives", primitives}}}},
      {"materials",
       {material("frame", 0.25, 0.25, 0.25, 1.0), material("rotor_cw", 0.85, 0.2, 0.2, 0.6),
        material("rotor_ccw", 0.2, 0.35, 0.85, 0.6)}},
      {"buffers", {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}}},
      {"bufferViews", views},
      {"accessors", accessors},
  };
  return j.dump();
}

}  // namespace dodeca::io
