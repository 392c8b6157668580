#pragma once
// The stereo camera's file form inside another document (the trainer box's
// calibration camera): the same rules, the keys prefixed with `path`.
// Private to core/sim.

#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/sim/stereo_camera.hpp"

namespace lapsurgie::sim {

/// Throws io::rules::Refusal naming "<path>.<key>" and the rule.
StereoCamera stereo_camera_from_json(const nlohmann::json& document, const std::string& path);

/// find_stereo_camera_violation with the keys prefixed by `path`.
std::string find_stereo_camera_violation(const StereoCamera& camera, const std::string& path);

}  // namespace lapsurgie::sim
