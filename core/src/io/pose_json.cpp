#include "lapsurgie/io/pose_json.hpp"

#include <string>

#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::io {
namespace {

using nlohmann::json;

// Built by appending: GCC 12 at -O3 reports a false -Wrestrict for "'" + string.
std::string quoted(std::string_view key) {
  std::string text(1, '\'');
  text.append(key);
  text.push_back('\'');
  return text;
}

// Fills `out` with `size` finite numbers from a JSON array, or says why not.
std::optional<std::string> read_numbers(const json& value, std::size_t size, double* out) {
  if (!value.is_array() || value.size() != size) {
    return "must be an array of " + std::to_string(size) + " numbers";
  }
  for (std::size_t i = 0; i < size; ++i) {
    if (!value[i].is_number()) return "element " + std::to_string(i) + " is not a number";
    out[i] = value[i].get<double>();
    if (!std::isfinite(out[i])) return "element " + std::to_string(i) + " is not finite";
  }
  return std::nullopt;
}

}  // namespace

Expected<Eigen::Vector3d> read_point(const json& document, std::string_view key) {
  const std::string name(key);
  if (!document.contains(name)) return Error{"key " + quoted(key) + ": missing"};
  Eigen::Vector3d point;
  if (auto problem = read_numbers(document.at(name), 3, point.data())) {
    return Error{"key " + quoted(key) + ": " + *problem};
  }
  return point;
}

Expected<Eigen::Isometry3d> read_pose(const json& document, std::string_view key) {
  const std::string name(key);
  if (!document.contains(name)) return Error{"key " + quoted(key) + ": missing"};
  const json& pose = document.at(name);
  if (!pose.is_object()) return Error{"key " + quoted(key) + ": must be an object {\"p\", \"q\"}"};
  const auto position = read_point(pose, "p");
  if (!position) return Error{"key " + quoted(key) + ": " + position.error().message};
  if (!pose.contains("q")) return Error{"key " + quoted(key) + ": key 'q': missing"};
  Eigen::Vector4d q_xyzw;
  if (auto problem = read_numbers(pose.at("q"), 4, q_xyzw.data())) {
    return Error{"key " + quoted(key) + ": key 'q': " + *problem + " [x, y, z, w]"};
  }
  auto made = math::make_pose(*position, q_xyzw);
  if (!made) return Error{"key " + quoted(key) + ": " + made.error().message};
  return made;
}

nlohmann::ordered_json pose_to_json(const Eigen::Isometry3d& a_T_b) {
  const Eigen::Quaterniond q = math::canonical_quaternion(a_T_b.linear());
  const Eigen::Vector3d& p = a_T_b.translation();
  return {{"p", {p.x(), p.y(), p.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}

}  // namespace lapsurgie::io
