#include "lapsurgie/tools/g1_kin_protocol.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "json_lines.hpp"
#include <optional>

#include "lapsurgie/io/pose_json.hpp"

namespace lapsurgie::tools {
namespace {

using detail::InvalidLine;
using detail::invalid_line;
using detail::parse_object;
using detail::start_output;

using nlohmann::json;
using nlohmann::ordered_json;

// The waist's default: upright (yaw, roll, pitch 0).
const robot::WaistVector kUprightWaist = robot::WaistVector::Zero();

bool present(const json& input, const char* key) { return input.contains(key) && !input.at(key).is_null(); }

// `N` finite numbers at input[key], or the default when the key is absent.
template <int N>
Eigen::Matrix<double, N, 1> read_vector(const json& input, const char* key, const char* unit,
                                        const std::optional<Eigen::Matrix<double, N, 1>>& fallback) {
  if (!present(input, key)) {
    if (fallback) return *fallback;
    throw InvalidLine{std::string("key '") + key + "': missing"};
  }
  const json& value = input.at(key);
  const std::string rule = std::string("key '") + key + "': must be an array of " + std::to_string(N) +
                           " finite numbers (" + unit + ")";
  if (!value.is_array() || value.size() != static_cast<std::size_t>(N)) throw InvalidLine{rule};
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const json& element = value[static_cast<std::size_t>(i)];
    if (!element.is_number()) throw InvalidLine{rule};
    out(i) = element.get<double>();
    if (!std::isfinite(out(i))) throw InvalidLine{rule};
  }
  return out;
}

teleop::Arm read_arm(const json& input) {
  if (!input.contains("arm") || !input.at("arm").is_string()) {
    throw InvalidLine{"key 'arm': must be \"left\" or \"right\""};
  }
  const auto arm = teleop::arm_from_string(input.at("arm").get<std::string>());
  if (!arm) throw InvalidLine{"key 'arm': must be \"left\" or \"right\""};
  return *arm;
}

template <int N>
json to_array(const Eigen::Matrix<double, N, 1>& vector) {
  json out = json::array();
  for (int i = 0; i < N; ++i) out.push_back(vector(i));
  return out;
}

std::array<robot::G1ArmIk, 2> make_iks(const robot::G1Model& model, const robot::IkOptions& options) {
  return {robot::G1ArmIk(model.arm(teleop::Arm::left), options),
          robot::G1ArmIk(model.arm(teleop::Arm::right), options)};
}

}  // namespace

G1KinLineProcessor::G1KinLineProcessor(G1KinMode mode, const robot::G1Model& model, bool time_solves,
                                       const robot::IkOptions& options)
    : mode_(mode), iks_(make_iks(model, options)), time_solves_(time_solves) {}

std::string G1KinLineProcessor::process(std::string_view line) const noexcept {
  try {
    return mode_ == G1KinMode::forward ? forward(line) : inverse(line);
  } catch (const InvalidLine& invalid) {
    return invalid_line(line, invalid.message);
  } catch (const std::exception& error) {
    return invalid_line(line, std::string("internal error: ") + error.what());
  }
}

std::string G1KinLineProcessor::forward(std::string_view line) const {
  const json input = parse_object(line);
  const robot::G1ArmChain& chain = iks_[teleop::index_of(read_arm(input))].chain();
  const robot::ArmVector q = read_vector<7>(input, "q", "rad", std::nullopt);
  const robot::WaistVector waist = read_vector<3>(input, "waist", "rad", kUprightWaist);
  bool within_limits = true;
  for (std::size_t i = 0; i < 7; ++i) {
    const double value = q(static_cast<int>(i));
    within_limits = within_limits && value >= chain.limits()[i].lower && value <= chain.limits()[i].upper;
  }
  ordered_json output = start_output(input, "ok");
  output["wrist"] = io::pose_to_json(chain.pelvis_T_wrist(waist, q));
  output["within_limits"] = within_limits;
  return output.dump();
}

std::string G1KinLineProcessor::inverse(std::string_view line) const {
  const json input = parse_object(line);
  const robot::G1ArmIk& ik = iks_[teleop::index_of(read_arm(input))];
  auto target = io::read_pose(input, "target");
  if (!target) throw InvalidLine{target.error().message};
  const robot::ArmVector seed = read_vector<7>(input, "seed", "rad", ik.options().posture);
  const robot::WaistVector waist = read_vector<3>(input, "waist", "rad", kUprightWaist);
  double dt = std::numeric_limits<double>::infinity();
  if (present(input, "dt")) {
    const json& value = input.at("dt");
    if (!value.is_number() || !(value.get<double>() > 0.0) || !std::isfinite(value.get<double>())) {
      throw InvalidLine{"key 'dt': must be a finite number > 0 (s)"};
    }
    dt = value.get<double>();
  }

  const auto started = std::chrono::steady_clock::now();
  const robot::IkResult result = ik.solve(*target, waist, seed, dt);
  const auto solve_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - started)
          .count();

  ordered_json output = start_output(input, robot::to_string(result.status));
  output["q"] = to_array<7>(result.q);
  output["pos_err"] = result.position_error;
  output["rot_err"] = result.rotation_error;
  output["iterations"] = result.iterations;
  output["speed_limited"] = result.speed_limited;
  if (time_solves_) output["solve_ns"] = solve_ns;
  return output.dump();
}

}  // namespace lapsurgie::tools
