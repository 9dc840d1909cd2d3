// Validation of the glTF export by reloading it with tinygltf (Debian ships it as a shared
// library, so TINYGLTF_IMPLEMENTATION is not defined here).
#include <tiny_gltf.h>

#include <limits>
#include <string>

#include "dodeca/io/exports.hpp"
#include "dodeca/status.hpp"

namespace dodeca::io {

GltfSummary parse_gltf(const std::string& json) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadASCIIFromString(&model, &err, &warn, json.c_str(), static_cast<unsigned>(json.size()), ""))
    throw InputError("gltf: tinygltf could not load the document: " + err);
  GltfSummary s;
  s.meshes = static_cast<int>(model.meshes.size());
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& mesh : model.meshes) {
    for (const auto& prim : mesh.primitives) {
      ++s.primitives;
      const auto& pos = model.accessors.at(static_cast<std::size_t>(prim.attributes.at("POSITION")));
      s.vertices += static_cast<int>(pos.count);
      if (prim.indices >= 0) s.triangles += static_cast<int>(model.accessors.at(static_cast<std::size_t>(prim.indices)).count / 3);
      if (pos.minValues.size() == 3 && pos.maxValues.size() == 3) {
        // glTF (x, y, z) = body (x, z, −y).
        const Vector3 mn(pos.minValues[0], -pos.maxValues[2], pos.minValues[1]);
        const Vector3 mx(pos.maxValues[0], -pos.minValues[2], pos.maxValues[1]);
        lo = lo.cwiseMin(mn);
        hi = hi.cwiseMax(mx);
      }
    }
  }
  s.min_B = lo;
  s.max_B = hi;
  return s;
}

}  // namespace dodeca::io
