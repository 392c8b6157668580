#pragma once
// The shipped trainer box, compiled in at build time from
// resources/trainer/trainer-box.json (generated from
// resources/shipped_trainer_box.cpp.in), so the simulator runs without the
// source tree.

#include <string_view>

namespace lapsurgie::sim {

std::string_view shipped_trainer_box_json() noexcept;
std::string_view shipped_trainer_box_name() noexcept;

}  // namespace lapsurgie::sim
