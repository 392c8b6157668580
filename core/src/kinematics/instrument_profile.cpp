#include "lapsurgie/kinematics/instrument_profile.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lapsurgie/io/json_document.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics {
namespace {

using nlohmann::json;

std::string describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Each rule: a check on the SI value and the words that explain it.
std::optional<std::string> positive_finite(const char* key, double value, const char* what) {
  if (std::isfinite(value) && value > 0.0) return std::nullopt;
  return std::string("key '") + key + "': must be " + what + " (got " + describe(value) + ")";
}

// m: a laparoscopic instrument's handle spacing and shaft are well under
// these; a larger value is a unit error (mm as m), and the solver would
// accept it and place the tip where no port is.
constexpr double kMaxHandleSpacing = 0.5;   // l12
constexpr double kMaxShaftLength = 1.0;     // l1
constexpr double kMaxWristOffset = 0.5;     // each coordinate of t_offset

std::optional<std::string> length_up_to(const char* key, double value, double max) {
  if (std::isfinite(value) && value > 0.0 && value <= max) return std::nullopt;
  return std::string("key '") + key + "': must be a positive length in m, at most " + describe(max) +
         " (got " + describe(value) + ")";
}

std::optional<std::string> angle_in(const char* key, double radians, double low_deg,
                                    double high_deg, bool high_inclusive) {
  const double degrees = math::rad_to_deg(radians);
  const bool ok = std::isfinite(degrees) && degrees > low_deg &&
                  (high_inclusive ? degrees <= high_deg : degrees < high_deg);
  if (ok) return std::nullopt;
  return std::string("key '") + key + "': must be an angle in (" + describe(low_deg) + ", " +
         describe(high_deg) + (high_inclusive ? "]" : ")") + " degrees (got " +
         describe(degrees) + ")";
}

const std::set<std::string>& known_keys() {
  static const std::set<std::string> keys{"name", "note", "l12", "l1", "k", "theta_max_deg",
                                          "t_offset", "w_t", "w_a", "jaw_max_deg"};
  return keys;
}

// Reads a required number; the message names the key and the rule.
double require_number(const json& document, const char* key) {
  if (!document.contains(key)) throw std::runtime_error(std::string("key '") + key + "': missing");
  const json& value = document.at(key);
  if (!value.is_number()) {
    throw std::runtime_error(std::string("key '") + key + "': must be a number (got " +
                             value.type_name() + ")");
  }
  return value.get<double>();
}

InstrumentProfile profile_from_json(const json& document) {
  if (!document.is_object()) throw std::runtime_error("the document must be a JSON object");
  for (const auto& item : document.items()) {
    if (!known_keys().contains(item.key())) {
      throw std::runtime_error("key '" + item.key() +
                               "': unknown (allowed: name, note, l12, l1, k, theta_max_deg, "
                               "t_offset, w_t, w_a, jaw_max_deg)");
    }
  }
  InstrumentProfile profile;
  if (!document.contains("name")) throw std::runtime_error("key 'name': missing");
  if (!document.at("name").is_string()) throw std::runtime_error("key 'name': must be a string");
  profile.name = document.at("name").get<std::string>();
  if (document.contains("note")) {
    if (!document.at("note").is_string()) throw std::runtime_error("key 'note': must be a string");
    profile.note = document.at("note").get<std::string>();
  }
  profile.l12 = require_number(document, "l12");
  profile.l1 = require_number(document, "l1");
  profile.k = require_number(document, "k");
  profile.theta_max = math::deg_to_rad(require_number(document, "theta_max_deg"));
  profile.w_t = require_number(document, "w_t");
  profile.w_a = require_number(document, "w_a");
  profile.jaw_max = math::deg_to_rad(require_number(document, "jaw_max_deg"));

  if (!document.contains("t_offset")) throw std::runtime_error("key 't_offset': missing");
  const json& offset = document.at("t_offset");
  if (!offset.is_array() || offset.size() != 3 ||
      !std::all_of(offset.begin(), offset.end(), [](const json& v) { return v.is_number(); })) {
    throw std::runtime_error("key 't_offset': must be an array of 3 numbers [x, y, z] in m");
  }
  profile.t_offset = {offset[0].get<double>(), offset[1].get<double>(), offset[2].get<double>()};
  return profile;
}

}  // namespace

std::optional<std::string> find_profile_violation(const InstrumentProfile& p) {
  if (p.name.empty()) return "key 'name': must not be empty";
  if (auto v = length_up_to("l12", p.l12, kMaxHandleSpacing)) return v;
  if (auto v = length_up_to("l1", p.l1, kMaxShaftLength)) return v;
  if (!(p.l1 > p.l12)) {
    return "key 'l1': must be longer than l12 (" + describe(p.l12) +
           " m), or no configuration is valid (got " + describe(p.l1) + ")";
  }
  if (auto v = positive_finite("k", p.k, "a positive gearing ratio")) return v;
  if (auto v = angle_in("theta_max_deg", p.theta_max, 0.0, 90.0, false)) return v;
  // At k θmax = 90° the decomposition reaches its gimbal edge; beyond it, two
  // exact in-limit solutions exist and the inverse is no longer unique.
  if (!(p.k * p.theta_max <= M_PI / 2.0 + 1e-12)) {
    return "key 'theta_max_deg': k · theta_max must not exceed 90 degrees for a unique inverse "
           "(got " + describe(math::rad_to_deg(p.k * p.theta_max)) + ")";
  }
  if (!p.t_offset.allFinite()) return "key 't_offset': must be finite";
  if (!(p.t_offset.array().abs() <= kMaxWristOffset).all()) {
    return "key 't_offset': each coordinate must be within ±" + describe(kMaxWristOffset) +
           " m of handle 1 (got [" + describe(p.t_offset.x()) + ", " + describe(p.t_offset.y()) + ", " +
           describe(p.t_offset.z()) + "])";
  }
  if (auto v = positive_finite("w_t", p.w_t, "a positive weight in 1/m")) return v;
  if (auto v = positive_finite("w_a", p.w_a, "a positive weight in 1/rad")) return v;
  if (auto v = angle_in("jaw_max_deg", p.jaw_max, 0.0, 90.0, true)) return v;
  return std::nullopt;
}

Expected<InstrumentProfile> parse_profile(std::string_view json_text, std::string_view source) {
  const std::string prefix = std::string(source) + ": ";
  const auto parsed = io::parse_json_document(json_text, source);
  if (!parsed) return parsed.error();
  const json& document = parsed.value();
  try {
    InstrumentProfile profile = profile_from_json(document);
    if (auto violation = find_profile_violation(profile)) return Error{prefix + *violation};
    return profile;
  } catch (const std::exception& error) {
    return Error{prefix + error.what()};
  }
}

Expected<InstrumentProfile> load_profile(const std::filesystem::path& file) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_profile(*text, file.string());
}

const InstrumentProfile& shipped_profile() {
  // The shipped file is checked by the tests; failing here is a build defect.
  static const InstrumentProfile profile = [] {
    auto parsed = parse_profile(shipped_profile_json(), shipped_profile_name());
    if (!parsed) throw std::logic_error(parsed.error().message);
    return parsed.value();
  }();
  return profile;
}

}  // namespace lapsurgie::kinematics
