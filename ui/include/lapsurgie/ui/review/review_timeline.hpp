#pragma once
// What the review window shows at one time of a recording (docs/recording.md
// "Review"), as plain functions of the Recording: the cycle, the video frame
// and the events at a time, the HUD's inputs as the surgeon's window had
// them, and the CSV export. Times are the bag's: system clock ns.

#include <QString>
#include <QStringList>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/ui/video/hud.hpp"

namespace lapsurgie::ui::review {

/// The HUD says FROZEN when the newest frame is older than this (s).
inline constexpr double kFrozenAfterS = 0.5;

/// One line of the events list: a journal entry or a task event.
struct ReviewEvent {
  std::int64_t wall_ns = 0;
  QString kind;  ///< "fault", "operator action", "task" …
  QString text;  ///< "left master_stale: …"
  bool fault = false;
};

/// The journal's entries and the task events, in time order (stable).
std::vector<ReviewEvent> review_events(const devices::recording::Recording& recording);
/// The newest element whose time is ≤ wall_ns; none before the first.
std::optional<std::size_t> cycle_index_at(const devices::recording::Recording& recording, std::int64_t wall_ns);
std::optional<std::size_t> frame_index_at(const devices::recording::Recording& recording, std::int64_t wall_ns);
std::optional<std::size_t> event_index_at(const std::vector<ReviewEvent>& events, std::int64_t wall_ns);

/// The active faults at cycle `cycle` as the console's HUD listed them: the
/// arms in fault and a console-wide latched fault, each with the newest
/// fault entry of the journal up to the cycle.
QStringList faults_at(const devices::recording::Recording& recording, std::size_t cycle);
/// The video side of the HUD at wall_ns with `frame` shown: the newest
/// frame's age (FROZEN past kFrozenAfterS, NO VIDEO without one), the frame
/// rate over the last second, the latency (decode − capture stamp) over the
/// last 2 s, and the video source's last stalled/lost message.
video::HudVideo hud_video_at(const devices::recording::Recording& recording, std::int64_t wall_ns,
                             std::optional<std::size_t> frame);
/// Whether the session ran with --insecure (the HUD said UNSECURED LINK).
bool unsecured_link(const devices::recording::Recording& recording);

/// Header of review_csv.
std::string review_csv_header();
/// Every cycle with from_wall_ns ≤ wall_ns ≤ to_wall_ns, one row each: t in
/// s from the recording's start, then per arm (left, right) state,
/// theta1_deg, theta2_deg, insertion_mm (empty when the arm published
/// nothing), jaw_deg, ik_status (empty when no inverse ran), published (0/1).
std::string review_csv(const devices::recording::Recording& recording, std::int64_t from_wall_ns,
                       std::int64_t to_wall_ns);

}  // namespace lapsurgie::ui::review
