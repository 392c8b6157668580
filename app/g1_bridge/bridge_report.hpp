#pragma once
// lapsurgie-g1-bridge --report: what happened, as JSON (docs/g1.md "Report").

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bridge_loop.hpp"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"

namespace lapsurgie::app {

struct BridgeRun {
  const robot::G1BridgeController* controller = nullptr;
  const robot::G1Model* model = nullptr;
  const BridgeLoop* loop = nullptr;
  double t0 = 0.0;          ///< loop clock at start: report times are relative to it
  double duration = 0.0;    ///< s
  std::string stop_reason;  ///< "run-for", "SIGINT", "SIGTERM"
  std::uint64_t mailbox_dropped = 0;
  devices::dds::G1LinkStatistics robot_link;
  devices::dds::PatientSideStatistics console_link;
  int console_domain = 0, robot_domain = 0;
  std::vector<teleop::Event> events;  ///< the first ones, kept by main
};

nlohmann::ordered_json make_bridge_report(const BridgeRun& run);
Expected<bool> write_bridge_report(const nlohmann::ordered_json& report, const std::filesystem::path& file);

}  // namespace lapsurgie::app
