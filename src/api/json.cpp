#include "dodeca/api/json.hpp"

#include <cmath>
#include <sstream>

namespace dodeca::api {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string plain(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(num(m(r, c)));
    j.push_back(std::move(row));
  }
  return j;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(num(v(i)));
  return j;
}

nlohmann::json vector3_json(const Vector3& v) { return {num(v.x()), num(v.y()), num(v.z())}; }

}  // namespace dodeca::api
