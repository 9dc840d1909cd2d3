#pragma once
/// @file JSON conventions shared by every front end (CLI `--json`, Python, HTTP): matrices as
/// row-major nested arrays, vectors as arrays, and never a NaN or an infinity — a number that is
/// not finite is written as `null`.

#include <nlohmann/json.hpp>
#include <string>

#include "dodeca/types.hpp"

namespace dodeca::api {

/// `v`, or null when it is not finite (JSON has no NaN or infinity).
[[nodiscard]] nlohmann::json num(double v);

/// A number as a user would write it in a message (`0.5`, `1e-06`, `60`): no trailing zeros.
[[nodiscard]] std::string plain(double v);

/// [[row 0 ...], [row 1 ...], ...]; non-finite entries as null.
[[nodiscard]] nlohmann::json matrix_json(const Eigen::MatrixXd& m);

/// [v0, v1, ...]; non-finite entries as null.
[[nodiscard]] nlohmann::json vector_json(const Eigen::VectorXd& v);

/// [x, y, z]; non-finite entries as null.
[[nodiscard]] nlohmann::json vector3_json(const Vector3& v);

}  // namespace dodeca::api
