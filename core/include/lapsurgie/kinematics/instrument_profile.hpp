#pragma once
// The geometry of one wristed instrument in its mount (kinematics.md), SI units.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::kinematics {

struct InstrumentProfile {
  std::string name;
  std::string note;               ///< free text, e.g. "reference values, not measured"
  double l12 = 0.0;               ///< handle 1 → handle 2 distance, m
  double l1 = 0.0;                ///< handle 2 → tool tip along the shaft, m
  double k = 0.0;                 ///< wrist gearing ratio
  double theta_max = 0.0;         ///< mechanical limit of |θ1|, |θ2|, rad
  Eigen::Vector3d t_offset = Eigen::Vector3d::Zero();  ///< h1_p_ee: handle 1 → robot wrist, m
  double w_t = 0.0;               ///< residual weight of the tip position, 1/m
  double w_a = 0.0;               ///< residual weight of the soft angle limit, 1/rad
  double jaw_max = 0.0;           ///< largest jaw opening, rad
};

/// The first rule the profile breaks, as "key: rule (got value)", or nothing.
std::optional<std::string> find_profile_violation(const InstrumentProfile& profile);

/// Parses a profile document (JSON, degrees for angles). `source` names the
/// file in messages: "<source>: key 'l12': must be a positive length in m (got -1)".
Expected<InstrumentProfile> parse_profile(std::string_view json_text, std::string_view source);

/// Reads and parses a profile file.
Expected<InstrumentProfile> load_profile(const std::filesystem::path& file);

/// The shipped ArtiSential profile (compiled in from resources/instruments).
const InstrumentProfile& shipped_profile();

}  // namespace lapsurgie::kinematics
