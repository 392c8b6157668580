#pragma once
// The shipped default console configuration, compiled in at build time from
// resources/config/console-default.json (generated from resources/shipped_config.cpp.in).

#include <string_view>

namespace lapsurgie::teleop {

std::string_view shipped_config_json() noexcept;
std::string_view shipped_config_name() noexcept;

}  // namespace lapsurgie::teleop
