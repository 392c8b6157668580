#pragma once
// The rules of a human-edited JSON document, the way the console
// configuration states them (resources/config/README.md): every key required
// unless optional, unknown keys refused, every value checked; a refusal names
// the dotted key and the rule. The loader catches Refusal and prefixes the
// file name. Private to core (the console configuration, the trainer box).

#include <Eigen/Geometry>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lapsurgie::io::rules {

/// "key '<dotted path>': <rule> (got <value>)".
class Refusal : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void refuse(const std::string& path, const std::string& rule);

/// "a.b" + "c" → "a.b.c"; "" + "c" → "c".
std::string join(const std::string& path, std::string_view key);
/// "pegs" + 2 → "pegs[2]".
std::string element(const std::string& path, std::size_t index);

/// Numbers as they appear in messages (10 significant digits).
std::string describe(double value);

/// An object whose keys are exactly `required` (plus any of `optional`).
void check_object(const nlohmann::json& value, const std::string& path,
                  std::initializer_list<const char*> required,
                  std::initializer_list<const char*> optional = {});

/// A finite number > 0, in `unit` (named in the message).
double positive_number(const nlohmann::json& object, const std::string& path, const char* key,
                       const char* unit);

/// [x, y, z], finite, metres.
Eigen::Vector3d point(const nlohmann::json& object, const std::string& path, const char* key);

/// m: how far from the robot base a position in its frame may be, per
/// coordinate (ports, RCMs, cameras, the trainer box): a G1 arm reaches about
/// 0.6 m; a value beyond this is a typo or a unit error (mm as m), never a
/// setup.
inline constexpr double kBaseFrameBound = 2.0;

/// [x, y, z], finite, metres, every coordinate within ±`bound` m of the
/// origin of the frame that `frame` names in the rule ("the robot base").
Eigen::Vector3d bounded_point(const nlohmann::json& object, const std::string& path, const char* key,
                              double bound, const char* frame);

/// Refuses `p` (read by the caller as `path`) unless every coordinate is
/// within ±`bound`, stated in `unit` = metres × `unit_per_m` ("mm", 1000).
void check_bounded(const Eigen::Vector3d& p, const std::string& path, double bound, const char* frame,
                   const char* unit = "m", double unit_per_m = 1.0);

/// [x, y, z], finite, every component > 0, metres.
Eigen::Vector3d positive_size(const nlohmann::json& object, const std::string& path,
                              const char* key);

/// [x, y, z], finite and not zero; returned normalised.
Eigen::Vector3d direction(const nlohmann::json& object, const std::string& path, const char* key);

/// [x, y, z, w], unit within 1e-6 (then normalised).
Eigen::Quaterniond quaternion(const nlohmann::json& object, const std::string& path, const char* key);

/// {"p": [x, y, z], "q": [x, y, z, w]}, q unit within 1e-6 (then normalised).
Eigen::Isometry3d pose(const nlohmann::json& object, const std::string& path, const char* key);

/// pose() whose "p" is a bounded_point (key "<key>.p" in the refusal).
Eigen::Isometry3d bounded_pose(const nlohmann::json& object, const std::string& path, const char* key,
                               double bound, const char* frame);

/// A JSON array (any length, elements checked by the caller).
const nlohmann::json& array(const nlohmann::json& object, const std::string& path,
                            const char* key);

/// An optional free-text string.
void optional_string(const nlohmann::json& object, const std::string& path, const char* key);

/// A value as messages show it: the number, or the JSON type's name.
std::string got(const nlohmann::json& value);

/// An integer in [low, high] (even when asked).
int integer(const nlohmann::json& object, const std::string& path, const char* key, int low,
            int high, bool even = false);

/// A number in (low, high] (low_open) or [low, high], in `unit`.
double number_in(const nlohmann::json& object, const std::string& path, const char* key,
                 double low, double high, bool low_open, const char* unit);

/// A string (non-empty unless allowed); `what` says what it names.
std::string text(const nlohmann::json& object, const std::string& path, const char* key,
                 bool allow_empty, const char* what);

}  // namespace lapsurgie::io::rules
