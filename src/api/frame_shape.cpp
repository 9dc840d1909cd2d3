#include "dodeca/api/frame_shape.hpp"

#include "dodeca/api/json.hpp"

namespace dodeca::api {

nlohmann::json frame_shape_json(const StructureReport& r) {
  const structure::Frame& f = r.analysis->frame();
  nlohmann::json joints = nlohmann::json::array(), members = nlohmann::json::array();
  for (const Vector3& p : f.joints) joints.push_back(vector3_json(p * f.length_unit_m));
  for (const auto& m : f.members) members.push_back({m[0], m[1]});
  const auto& fields = r.load_case.fields;
  nlohmann::json disp = nlohmann::json::array();
  for (Eigen::Index j = 0; j < fields.displacement.cols(); ++j)
    disp.push_back(vector3_json(fields.displacement.col(j)));
  return {{"joints_m", joints}, {"members", members}, {"displacement_m", disp},
          {"axial_load_n", vector_json(fields.axial_load)}, {"load_case", r.load_case.name}};
}

}  // namespace dodeca::api
