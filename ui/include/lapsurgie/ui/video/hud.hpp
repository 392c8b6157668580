#pragma once
// The head-up display drawn over the surgeon's video, identically in both
// eyes at one depth (the same disparity): each arm's state as a word on its
// colour (never colour alone), a θ warning near or at the instrument's limit
// with the angle in degrees, the active faults, the stream's latency and
// frame rate, and a large FROZEN / NO VIDEO warning that nothing hides.

#include <QColor>
#include <QFont>
#include <QList>
#include <QLocale>
#include <QRect>
#include <QString>
#include <QStringList>
#include <array>
#include <optional>

#include "lapsurgie/teleop/telemetry.hpp"
#include "lapsurgie/ui/arms_panel.hpp"
#include "lapsurgie/video/sbs_layout.hpp"
#include "lapsurgie/video/video_stats.hpp"

class QPainter;

namespace lapsurgie::ui::video {

struct HudArm {
  teleop::ArmState state = teleop::ArmState::disabled;
  ThetaLevel theta_level = ThetaLevel::normal;  ///< of the worse passive angle
  int theta_index = 1;     ///< which passive angle is the worse: 1 or 2
  double theta_deg = 0.0;  ///< its value, degrees
};

/// What the teleoperation side puts in the HUD (the lead fills it from the
/// telemetry pump, e.g. with hud_state_from()).
struct HudState {
  std::array<HudArm, 2> arms{};  ///< indexed by teleop::index_of(arm)
  QStringList faults;            ///< active faults, one message each, for people
  /// The robot link runs plain DDS (--insecure): "UNSECURED LINK" stays on
  /// screen for the whole session (docs/security.md).
  bool unsecured_link = false;
};

/// What the video side puts in the HUD (the window takes it from its feed).
struct HudVideo {
  lapsurgie::video::VideoSummary summary;
  QString source_problem;  ///< the last source event's message while stalled or lost; "" otherwise
  /// Share of the picture's height at its top that the timestamp strip of
  /// the newest frame occupies (0: no frame yet). The information keeps
  /// below it, so that a camera or a person checking the strip on the
  /// display sees it whole (the console reads it from the decoded frame,
  /// not from the screen: the HUD never changes the latency measured).
  double stamp_strip_share = 0.0;
};

class VideoFeed;
/// The feed's summary, its last event's message while stalled or lost, and
/// its newest frame's strip share.
HudVideo hud_video(const VideoFeed& feed);

/// The arms of one telemetry record: state, and the worse passive angle
/// against its arm's limit θmax and the warning band (rad).
HudState hud_state_from(const teleop::TelemetryRecord& record, const std::array<double, 2>& theta_max_rad,
                        double warning_rad, const QStringList& faults = {});

struct VideoWarning {
  QString title;   ///< "NO VIDEO" or "FROZEN"
  QString detail;  ///< "last new frame 1.2 s ago — source lost: …"
};
/// NO VIDEO before the first presented frame, FROZEN while the summary says
/// frozen; nullopt while the image is live.
std::optional<VideoWarning> video_warning(const HudVideo& video, const QLocale& locale = QLocale());

/// "60 fps · latency p50 45 / p99 62 ms" (glass-to-glass over the last ~2 s;
/// "latency —" while none was measured).
QString hud_stream_text(const lapsurgie::video::VideoSummary& summary, const QLocale& locale = QLocale());

/// One text of the HUD as drawn, in output pixels (after the disparity
/// shift and, in half SBS, the squeeze): one line each.
struct HudItem {
  enum class Role { arm_state, theta, unsecured_link, fault, more_faults, stream, warning_title, warning_detail };
  Role role = Role::arm_state;
  int index = 0;     ///< arm_state, theta: the arm (0 left); fault: which fault
  QRect rect;        ///< the band filled with `background`; contains text_rect
  QRect text_rect;   ///< exactly the text's advance × line height
  QString text;
  QFont font;        ///< as drawn (stretched to 50 % in half SBS)
  QColor background; ///< invalid: none (the warning's texts lie on its box)
  QColor foreground;
};

struct HudLayout {
  QRect clip;         ///< the eye: nothing is drawn outside it
  QList<HudItem> items;
  QRect warning_box;  ///< FROZEN / NO VIDEO, white-framed red; empty while the image is live
  int warning_border = 0;
};

/// Where every text of one eye's HUD goes (see paint_hud). Fonts scale with
/// the eye's height (information 2.6 %, the warning's title 10 %; `font`
/// gives only the family), margins 5 % of the eye, and the information
/// stays below the timestamp strip and above the warning box's place (from
/// 45 % of the height). State words and θ values are never shortened; a
/// fault wraps onto two lines, then elides with "…"; beyond three faults
/// the third one's place says "+N more faults".
HudLayout hud_layout(const QRect& eye, int dx, double squeeze_x, const HudState& state, const HudVideo& video,
                     const QFont& font, bool show_information = true);
/// Both eyes' layouts, as paint_hud_in_both_eyes draws them.
std::array<HudLayout, 2> hud_layouts(const lapsurgie::video::SbsLayout& layout, lapsurgie::video::SbsMode mode,
                                     int disparity_px, const HudState& state, const HudVideo& video,
                                     const QFont& font, bool show_information = true);
void paint_hud_layout(QPainter& painter, const HudLayout& layout);

/// The HUD for one eye whose image occupies `eye` (output pixels), shifted
/// right by dx (clipped to `eye`). squeeze_x 0.5 for half side-by-side (the
/// display stretches it back), 1 for full. show_information false leaves
/// only the video warning.
void paint_hud(QPainter& painter, const QRect& eye, int dx, double squeeze_x, const HudState& state,
               const HudVideo& video, bool show_information = true);

/// The HUD in both eyes of `layout`, shifted by hud_disparity(mode,
/// disparity_px).
void paint_hud_in_both_eyes(QPainter& painter, const lapsurgie::video::SbsLayout& layout,
                            lapsurgie::video::SbsMode mode, int disparity_px, const HudState& state,
                            const HudVideo& video, bool show_information = true);

}  // namespace lapsurgie::ui::video
