#include "json_rules.hpp"

#include <cmath>
#include <sstream>

#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::io::rules {

using nlohmann::json;

// Built by appending: GCC 12 at -O3 reports a false -Wrestrict for "'" + string.
void refuse(const std::string& path, const std::string& rule) {
  std::string text("key '");
  text.append(path);
  text.append("': ");
  text.append(rule);
  throw Refusal(text);
}

std::string join(const std::string& path, std::string_view key) {
  std::string joined = path;
  if (!joined.empty()) joined.push_back('.');
  joined.append(key);
  return joined;
}

std::string element(const std::string& path, std::size_t index) {
  std::string text = path;
  text.push_back('[');
  text.append(std::to_string(index));
  text.push_back(']');
  return text;
}

std::string describe(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

void check_object(const json& value, const std::string& path,
                  std::initializer_list<const char*> required,
                  std::initializer_list<const char*> optional) {
  std::string allowed;
  for (const char* key : required) allowed += (allowed.empty() ? "" : ", ") + std::string(key);
  for (const char* key : optional) allowed += (allowed.empty() ? "" : ", ") + std::string(key);
  if (!value.is_object()) {
    if (path.empty()) throw Refusal("the document must be a JSON object");
    refuse(path, std::string("must be an object with keys ") + allowed + " (got " +
                     value.type_name() + ")");
  }
  for (const auto& item : value.items()) {
    bool known = false;
    for (const char* key : required) known = known || item.key() == key;
    for (const char* key : optional) known = known || item.key() == key;
    if (!known) refuse(join(path, item.key()), "unknown key (allowed: " + allowed + ")");
  }
  for (const char* key : required) {
    if (!value.contains(key)) refuse(join(path, key), "missing (every key is required)");
  }
}

double positive_number(const json& object, const std::string& path, const char* key,
                       const char* unit) {
  const json& value = object.at(key);
  if (!value.is_number()) {
    refuse(join(path, key), std::string("must be a number in ") + unit + " (got " +
                                value.type_name() + ")");
  }
  const double number = value.get<double>();
  if (!(std::isfinite(number) && number > 0.0)) {
    refuse(join(path, key), std::string("must be a positive number in ") + unit + " (got " +
                                describe(number) + ")");
  }
  return number;
}

namespace {

template <int N>
Eigen::Matrix<double, N, 1> numbers(const json& object, const std::string& path, const char* key,
                                    const std::string& rule) {
  const json& value = object.at(key);
  if (!value.is_array() || value.size() != static_cast<std::size_t>(N)) refuse(join(path, key), rule);
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const json& item = value[static_cast<std::size_t>(i)];
    if (!item.is_number()) refuse(join(path, key), rule);
    out[i] = item.get<double>();
    if (!std::isfinite(out[i])) refuse(join(path, key), rule);
  }
  return out;
}

}  // namespace

Eigen::Vector3d point(const json& object, const std::string& path, const char* key) {
  return numbers<3>(object, path, key, "must be an array of 3 finite numbers in m");
}

void check_bounded(const Eigen::Vector3d& p, const std::string& path, double bound, const char* frame,
                   const char* unit, double unit_per_m) {
  if ((p.array().abs() <= bound).all()) return;  // false for NaN too
  const Eigen::Vector3d shown = p * unit_per_m;
  refuse(path, "each coordinate must be within ±" + describe(bound * unit_per_m) + " " + unit + " of " + frame +
                   " (got [" + describe(shown.x()) + ", " + describe(shown.y()) + ", " + describe(shown.z()) + "])");
}

Eigen::Vector3d bounded_point(const json& object, const std::string& path, const char* key, double bound,
                              const char* frame) {
  const Eigen::Vector3d p = point(object, path, key);
  check_bounded(p, join(path, key), bound, frame);
  return p;
}

Eigen::Vector3d positive_size(const json& object, const std::string& path, const char* key) {
  const Eigen::Vector3d size =
      numbers<3>(object, path, key, "must be an array of 3 positive numbers in m");
  if (!(size.minCoeff() > 0.0)) {
    refuse(join(path, key), "must be an array of 3 positive numbers in m (got [" +
                                describe(size.x()) + ", " + describe(size.y()) + ", " +
                                describe(size.z()) + "])");
  }
  return size;
}

Eigen::Vector3d direction(const json& object, const std::string& path, const char* key) {
  const Eigen::Vector3d axis =
      numbers<3>(object, path, key, "must be an array of 3 finite numbers, not all zero");
  // A tolerance, not exact zero: normalising a vector of denormals is noise.
  if (!(axis.norm() > 1e-9)) refuse(join(path, key), "must be a direction: not all zero");
  return axis.normalized();
}

Eigen::Quaterniond quaternion(const json& object, const std::string& path, const char* key) {
  const Eigen::Vector4d q =
      numbers<4>(object, path, key, "must be an array of 4 finite numbers [x, y, z, w]");
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= math::kUnitQuaternionTolerance)) {
    refuse(join(path, key), "must be a unit quaternion [x, y, z, w], |q| within " +
                                describe(math::kUnitQuaternionTolerance) + " of 1 (got |q| = " +
                                describe(norm) + ")");
  }
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
}

Eigen::Isometry3d pose(const json& object, const std::string& path, const char* key) {
  const std::string here = join(path, key);
  check_object(object.at(key), here, {"p", "q"});
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = point(object.at(key), here, "p");
  out.linear() = quaternion(object.at(key), here, "q").toRotationMatrix();
  return out;
}

Eigen::Isometry3d bounded_pose(const json& object, const std::string& path, const char* key, double bound,
                               const char* frame) {
  const Eigen::Isometry3d out = pose(object, path, key);
  check_bounded(out.translation(), join(join(path, key), "p"), bound, frame);
  return out;
}

const json& array(const json& object, const std::string& path, const char* key) {
  const json& value = object.at(key);
  if (!value.is_array()) {
    refuse(join(path, key), std::string("must be an array (got ") + value.type_name() + ")");
  }
  return value;
}

void optional_string(const json& object, const std::string& path, const char* key) {
  if (object.contains(key) && !object.at(key).is_string()) {
    refuse(join(path, key), "must be a string");
  }
}

std::string got(const json& value) {
  return value.is_number() ? describe(value.get<double>()) : std::string(value.type_name());
}

int integer(const json& object, const std::string& path, const char* key, int low, int high,
            bool even) {
  const json& value = object.at(key);
  const std::string rule = std::string("must be ") + (even ? "an even integer" : "an integer") +
                           " in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
  if (!value.is_number()) refuse(join(path, key), rule + " (got " + got(value) + ")");
  const double number = value.get<double>();
  if (!(std::isfinite(number) && number == std::floor(number) && number >= low && number <= high)) {
    refuse(join(path, key), rule + " (got " + describe(number) + ")");
  }
  const int out = static_cast<int>(number);
  if (even && out % 2 != 0) refuse(join(path, key), rule + " (got " + std::to_string(out) + ")");
  return out;
}

// A number in (low, high] (low_open) or [low, high], in `unit`.
double number_in(const json& object, const std::string& path, const char* key, double low,
                 double high, bool low_open, const char* unit) {
  const json& value = object.at(key);
  const std::string rule = std::string("must be a number in ") + (low_open ? "(" : "[") +
                           describe(low) + ", " + describe(high) + "] " + unit;
  if (!value.is_number()) refuse(join(path, key), rule + " (got " + got(value) + ")");
  const double number = value.get<double>();
  if (!(std::isfinite(number) && (low_open ? number > low : number >= low) && number <= high)) {
    refuse(join(path, key), rule + " (got " + describe(number) + ")");
  }
  return number;
}

std::string text(const json& object, const std::string& path, const char* key, bool allow_empty,
                 const char* what) {
  const json& value = object.at(key);
  const std::string rule = std::string("must be ") + (allow_empty ? "a string: " : "a non-empty string: ") + what;
  if (!value.is_string()) refuse(join(path, key), rule + " (got " + got(value) + ")");
  std::string out = value.get<std::string>();
  if (!allow_empty && out.find_first_not_of(" \t") == std::string::npos) {
    refuse(join(path, key), rule + " (got \"" + out + "\")");
  }
  return out;
}

}  // namespace lapsurgie::io::rules
