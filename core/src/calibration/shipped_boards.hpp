#pragma once
// The shipped calibration targets, compiled in at build time from
// resources/calibration/*.json (resources/calibration/shipped_boards.cpp.in).

#include <string_view>

namespace lapsurgie::calibration {

std::string_view shipped_trainer_board_json() noexcept;
std::string_view shipped_trainer_board_name() noexcept;
std::string_view shipped_charuco_board_json() noexcept;
std::string_view shipped_charuco_board_name() noexcept;

}  // namespace lapsurgie::calibration
