#pragma once
// JSON form of poses and points on the command-line and file interfaces:
// poses are {"p":[x,y,z],"q":[x,y,z,w]} in SI units (interfaces.md).

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::io {

/// Reads `document[key]` as a pose; messages name the key and the rule.
Expected<Eigen::Isometry3d> read_pose(const nlohmann::json& document, std::string_view key);

/// Reads `document[key]` as a finite [x, y, z].
Expected<Eigen::Vector3d> read_point(const nlohmann::json& document, std::string_view key);

/// {"p":[..],"q":[x,y,z,w]} with the canonical (w ≥ 0) quaternion.
nlohmann::ordered_json pose_to_json(const Eigen::Isometry3d& a_T_b);

}  // namespace lapsurgie::io
