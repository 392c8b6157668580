#pragma once
// What the headless and the GUI console share to start a session: the demo's
// domain and the master input from its spec.

#include <memory>
#include <optional>
#include <string>

#include "console_options.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/devices/interactive_master.hpp"
#include "lapsurgie/devices/master_input.hpp"
#include "lapsurgie/devices/scripted_master.hpp"
#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::app {

/// The demo's DDS domain: private to this run (two demos on one machine do
/// not meet) and away from 0, where a real robot would be: 100 + pid % 66;
/// the demo G1's robot domain is 66 above it (demo_patient_side.hpp).
inline constexpr int kDemoDomainCount = 66;
int demo_domain();

/// The session the arguments ask for on `config`: the overrides, the demo's
/// private domain on this machine only, the DDS settings.
devices::SessionOptions session_options_for(const teleop::TeleopConfig& config, const SessionArguments& arguments);

/// A master input and, for the interactive one, the hands its pad moves.
struct MasterChoice {
  std::unique_ptr<devices::MasterInput> input;
  std::shared_ptr<devices::InteractiveHands> hands;  ///< null unless interactive
};

/// "dvrk", "script:FILE", "interactive" (only where a pad exists: the GUI)
/// or "demo" (the embedded peg-transfer cycle, repeating).
Expected<MasterChoice> make_master(const std::string& spec, const teleop::TeleopConfig& config,
                                   const devices::dds::DdsSettings& settings, bool interactive_allowed);

/// A warning line when the started session's loop thread did not get
/// real-time scheduling (a normal user without an rtprio limit): its
/// deadlines are then at the mercy of every other process. Empty otherwise.
std::optional<std::string> realtime_warning(const devices::TeleopSession& session);

}  // namespace lapsurgie::app
