#include "dodeca/structure/frame.hpp"

#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "dodeca/config/configuration.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/status.hpp"

namespace dodeca::structure {

namespace {

/// Cell size of the spatial hash as a multiple of the merge tolerance.
constexpr double kCellsPerTolerance = 16.0;

/// Spatial hash of points: finds an existing point within `tol` of a query in O(1).
class PointHash {
 public:
  explicit PointHash(double tol) : tol_(tol), cell_(tol * kCellsPerTolerance) {}

  /// Index of a stored point within tol of p, or -1.
  [[nodiscard]] int find(const Vector3& p, const std::vector<Vector3>& pts) const {
    const auto c = cell_of(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = map_.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == map_.end()) continue;
          for (int idx : it->second)
            if ((pts[static_cast<std::size_t>(idx)] - p).norm() <= tol_) return idx;
        }
    return -1;
  }
  void insert(const Vector3& p, int idx) {
    const auto c = cell_of(p);
    map_[key(c[0], c[1], c[2])].push_back(idx);
  }

 private:
  [[nodiscard]] std::array<long long, 3> cell_of(const Vector3& p) const {
    return {static_cast<long long>(std::floor(p.x() / cell_)), static_cast<long long>(std::floor(p.y() / cell_)),
            static_cast<long long>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t key(long long x, long long y, long long z) {
    // Mix the three cell indices (no packing: coordinates are unbounded).
    std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    return h;
  }
  double tol_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> map_;
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

double Frame::member_length(int i) const {
  const auto& m = members.at(static_cast<std::size_t>(i));
  return (joints.at(static_cast<std::size_t>(m[1])) - joints.at(static_cast<std::size_t>(m[0]))).norm();
}

std::string FrameOptions::validate() const {
  std::ostringstream os;
  if (!std::isfinite(merge_tolerance) || merge_tolerance <= 0.0 || merge_tolerance >= 0.1) {
    os << "frame.merge_tolerance: must be in (0, 0.1) inradius units, got " << merge_tolerance;
    return os.str();
  }
  if (!std::isfinite(length_unit_m) || length_unit_m < 0.0) {
    os << "frame.length_unit_m: must be finite and >= 0 (0 = module inradius), got " << length_unit_m;
    return os.str();
  }
  return {};
}

Frame build_frame(const Configuration& config, const FrameOptions& options) {
  if (auto why = options.validate(); !why.empty()) throw InputError(why);
  const auto& D = geometry::dodecahedron();
  const double unit = options.length_unit_m > 0.0 ? options.length_unit_m : config.params().inradius_m;
  Frame f;
  f.length_unit_m = unit;
  const int n = config.size();
  f.module_joints.resize(static_cast<std::size_t>(n));
  f.members.reserve(static_cast<std::size_t>(30 * n));
  f.member_module.reserve(static_cast<std::size_t>(30 * n));
  // Definition IV.1 in inradius units (so the merge tolerance is unit-free); joint_m() scales.
  std::vector<Vector3> pts;
  pts.reserve(static_cast<std::size_t>(20 * n));
  PointHash hash(options.merge_tolerance);
  for (int i = 0; i < n; ++i) {
    for (int g = 0; g < geometry::kNumVertices; ++g) {
      const Vector3 p = config.position(i) + D.vertices[static_cast<std::size_t>(g)];
      int idx = hash.find(p, pts);
      if (idx < 0) {
        idx = static_cast<int>(pts.size());
        pts.push_back(p);
        hash.insert(p, idx);
      }
      f.module_joints[static_cast<std::size_t>(i)][static_cast<std::size_t>(g)] = idx;
    }
    // Definition IV.2: the 30 edges of module i.
    for (const auto& e : D.edges) {
      const auto& mj = f.module_joints[static_cast<std::size_t>(i)];
      f.members.push_back({mj[static_cast<std::size_t>(e[0])], mj[static_cast<std::size_t>(e[1])]});
      f.member_module.push_back(i);
    }
  }
  f.joints = std::move(pts);  // inradius units; joint_m() scales by length_unit_m
  return f;
}

std::vector<std::vector<int>> frame_components(const Frame& frame) {
  const int n = frame.num_joints();
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& m : frame.members) {
    if (m[0] < 0 || m[1] < 0 || m[0] >= n || m[1] >= n) continue;
    const int a = find_root(parent, m[0]);
    const int b = find_root(parent, m[1]);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
  std::unordered_map<int, std::size_t> comp_of_root;
  std::vector<std::vector<int>> comps;
  for (int j = 0; j < n; ++j) {
    const int r = find_root(parent, j);
    auto [it, inserted] = comp_of_root.try_emplace(r, comps.size());
    if (inserted) comps.emplace_back();
    comps[it->second].push_back(j);
  }
  return comps;
}

void validate_frame(const Frame& frame, double coincidence_tolerance) {
  const int n = frame.num_joints();
  if (n < 2) throw InputError("frame: needs at least 2 joints, got " + std::to_string(n));
  if (frame.members.empty()) throw InputError("frame: has no members");
  for (int j = 0; j < n; ++j) {
    if (!frame.joints[static_cast<std::size_t>(j)].allFinite())
      throw InputError("frame.joints[" + std::to_string(j) + "]: coordinates must be finite");
  }
  for (int i = 0; i < frame.num_members(); ++i) {
    const auto& m = frame.members[static_cast<std::size_t>(i)];
    for (int k = 0; k < 2; ++k) {
      if (m[static_cast<std::size_t>(k)] < 0 || m[static_cast<std::size_t>(k)] >= n) {
        std::ostringstream os;
        os << "frame.members[" << i << "]: joint index " << m[static_cast<std::size_t>(k)] << " out of range [0, "
           << n - 1 << "]";
        throw InputError(os.str());
      }
    }
    if (m[0] == m[1])
      throw InputError("frame.members[" + std::to_string(i) + "]: joins joint " + std::to_string(m[0]) +
                       " to itself");
    if (frame.member_length(i) <= coincidence_tolerance) {
      std::ostringstream os;
      os << "frame.members[" << i << "]: zero length (joints " << m[0] << " and " << m[1] << " coincide)";
      throw InputError(os.str());
    }
  }
  PointHash hash(coincidence_tolerance);
  for (int j = 0; j < n; ++j) {
    const int other = hash.find(frame.joints[static_cast<std::size_t>(j)], frame.joints);
    if (other >= 0) {
      std::ostringstream os;
      os << "frame.joints[" << j << "]: coincides with joint " << other << " (merge them)";
      throw InputError(os.str());
    }
    hash.insert(frame.joints[static_cast<std::size_t>(j)], j);
  }
  const auto comps = frame_components(frame);
  if (comps.size() > 1) {
    std::ostringstream os;
    os << "frame: disconnected, " << comps.size() << " components (";
    for (std::size_t c = 0; c < comps.size(); ++c) {
      if (c > 0) os << "; ";
      os << comps[c].size() << " joint" << (comps[c].size() == 1 ? "" : "s") << " incl. joint " << comps[c][0];
    }
    os << ")";
    throw InputError(os.str());
  }
}

}  // namespace dodeca::structure
