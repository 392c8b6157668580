#pragma once
// What the headless and the GUI console share to start a session: the demo's
// domain and the master input from its spec.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "console_options.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/devices/interactive_master.hpp"
#include "lapsurgie/devices/master_input.hpp"
#include "lapsurgie/devices/scripted_master.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "video_setup.hpp"

namespace lapsurgie::app {

/// The demo's DDS domain: private to this run (two demos on one machine do
/// not meet) and away from 0, where a real robot would be: 100 + pid % 66;
/// the demo G1's robot domain is 66 above it (demo_patient_side.hpp).
inline constexpr int kDemoDomainCount = 66;
int demo_domain();

/// The master the arguments name: --master, else "demo" with --demo, else "dvrk".
std::string master_spec(const SessionArguments& arguments);

/// The session the arguments ask for on `config`: the overrides, the demo's
/// private domain on this machine only, the DDS settings, whether the
/// keyboard pedals count (with a dVRK master only if `pedals` allows).
devices::SessionOptions session_options_for(const teleop::TeleopConfig& config, const SessionArguments& arguments);

/// Who requests engage besides the operator (teleop_session.hpp). With a
/// dVRK master: only --auto-engage (`auto_engage` true) asks, once per arm;
/// a scripted or demo master plays the operator unless told not to
/// (`auto_engage` false: --no-auto-engage).
devices::EngagePolicy engage_policy_for(const std::string& master, std::optional<bool> auto_engage);

/// For people: who asks to engage and whether the keyboard pedals count.
std::string describe_operator_inputs(const devices::SessionOptions& options);

/// Whether the loop holds the instruments when the picture stops
/// (video_lost), and if not why; said on stderr, in the window and the report.
struct VideoSupervision {
  bool enabled = false;
  double hold_after = 0.0;  ///< s, when enabled
  std::string why;          ///< when not enabled
};
/// Applies the video plan to the session's configuration (no video shown:
/// config.video.enabled false, so the loop does not wait for frames).
VideoSupervision supervise_video(const VideoPlan& plan, devices::SessionOptions& options);
/// "video_supervision": {"enabled": true, "hold_after_ms": 250} or {"enabled": false, "why": "…"}.
nlohmann::json video_supervision_json(const VideoSupervision& supervision);
/// For people: "video supervision off: <why>; …" (empty when on).
std::string video_supervision_warning(const VideoSupervision& supervision);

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
