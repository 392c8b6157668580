#pragma once
// The shipped instrument profile, compiled in at build time from
// resources/instruments/artisential-fenestrated.json.

#include <string_view>

namespace lapsurgie::kinematics {

std::string_view shipped_profile_json() noexcept;
std::string_view shipped_profile_name() noexcept;

}  // namespace lapsurgie::kinematics
