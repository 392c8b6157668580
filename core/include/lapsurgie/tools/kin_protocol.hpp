#pragma once
// The JSON Lines protocol of `lapsurgie-kin` (interfaces.md): one output line
// per input line; a bad line yields "status":"invalid" with an "error".

#include <string>
#include <string_view>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"

namespace lapsurgie::tools {

enum class KinMode { forward, inverse };

class KinLineProcessor {
 public:
  /// `time_solves` adds "solve_ns", the wall time of the solve alone.
  KinLineProcessor(KinMode mode, kinematics::InstrumentProfile profile, bool time_solves);

  /// The output line (without newline) for one input line. Never throws.
  [[nodiscard]] std::string process(std::string_view line) const noexcept;

 private:
  [[nodiscard]] std::string forward(std::string_view line) const;
  [[nodiscard]] std::string inverse(std::string_view line) const;

  KinMode mode_;
  kinematics::InverseMap inverse_map_;
  bool time_solves_;
};

}  // namespace lapsurgie::tools
