#include "lapsurgie/tools/kin_protocol.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

#include "json_lines.hpp"
#include <optional>

#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"

namespace lapsurgie::tools {
namespace {

using detail::InvalidLine;
using detail::invalid_line;
using detail::parse_object;
using detail::value_or_invalid;

using nlohmann::json;
using nlohmann::ordered_json;
using kinematics::Status;

ordered_json start_output(const json& input, Status status) {
  return detail::start_output(input, kinematics::to_string(status));
}


}  // namespace

KinLineProcessor::KinLineProcessor(KinMode mode, kinematics::InstrumentProfile profile,
                                   bool time_solves)
    : mode_(mode), inverse_map_(std::move(profile)), time_solves_(time_solves) {}

std::string KinLineProcessor::process(std::string_view line) const noexcept {
  try {
    return mode_ == KinMode::forward ? forward(line) : inverse(line);
  } catch (const InvalidLine& invalid) {
    return invalid_line(line, invalid.message);
  } catch (const std::exception& error) {
    return invalid_line(line, std::string("internal error: ") + error.what());
  }
}

std::string KinLineProcessor::forward(std::string_view line) const {
  const json input = parse_object(line);
  const kinematics::InstrumentProfile& profile = inverse_map_.profile();
  const Eigen::Vector3d base_p_rcm = value_or_invalid(io::read_point(input, "rcm"));
  const bool has_handle = input.contains("handle");
  if (has_handle == input.contains("ee")) {
    throw InvalidLine{"exactly one of 'handle' and 'ee' must be given"};
  }
  const Eigen::Isometry3d base_T_h1 =
      has_handle ? value_or_invalid(io::read_pose(input, "handle"))
                 : kinematics::handle_from_ee(profile, value_or_invalid(io::read_pose(input, "ee")));

  const kinematics::ForwardResult result = kinematics::forward_map(profile, base_T_h1, base_p_rcm);
  ordered_json output = start_output(input, result.status);
  if (!result.ok()) {
    output["error"] = result.error;
    return output.dump();
  }
  output["tip"] = io::pose_to_json(result.base_T_tt);
  output["ee"] = io::pose_to_json(kinematics::ee_from_handle(profile, base_T_h1));
  output["handle"] = io::pose_to_json(base_T_h1);
  output["theta1"] = result.theta1;
  output["theta2"] = result.theta2;
  output["insertion"] = result.insertion;
  output["within_limits"] = result.within_limits;
  return output.dump();
}

std::string KinLineProcessor::inverse(std::string_view line) const {
  const json input = parse_object(line);
  const Eigen::Vector3d base_p_rcm = value_or_invalid(io::read_point(input, "rcm"));
  const Eigen::Isometry3d base_T_tt = value_or_invalid(io::read_pose(input, "tip"));
  std::optional<Eigen::Isometry3d> seed;
  if (input.contains("seed") && !input.at("seed").is_null()) {
    seed = value_or_invalid(io::read_pose(input, "seed"));
  }

  const auto started = std::chrono::steady_clock::now();
  const kinematics::InverseResult result = inverse_map_.solve(base_T_tt, base_p_rcm, seed);
  const auto solve_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::steady_clock::now() - started)
                            .count();

  ordered_json output = start_output(input, result.status);
  if (result.has_pose()) {
    output["handle"] = io::pose_to_json(*result.base_T_h1);
    output["ee"] = io::pose_to_json(*result.base_T_ee);
    output["theta1"] = result.theta1;
    output["theta2"] = result.theta2;
    output["insertion"] = result.insertion;
    output["pos_err"] = result.position_residual;
    output["rot_err"] = result.orientation_residual;
    output["limit_active"] = result.limit_active;
    if (result.limit_active) output["limit"] = result.error;
  } else {
    output["error"] = result.error;
  }
  output["iterations"] = result.iterations;
  if (time_solves_) output["solve_ns"] = solve_ns;
  return output.dump();
}

}  // namespace lapsurgie::tools
