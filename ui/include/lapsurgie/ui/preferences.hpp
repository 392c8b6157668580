#pragma once
// The console's own preferences (not the teleoperation configuration, which
// is a file shared with the headless console): the plots' warning band, the
// keyboard stand-ins of the foot pedals and this station's head-mounted
// display. Kept in QSettings; read once at start and changed through the
// settings dialog.

#include <QKeySequence>
#include <QString>
#include <optional>

#include "lapsurgie/video/sbs_layout.hpp"

class QSettings;

namespace lapsurgie::ui {

struct Preferences {
  static constexpr int kMinHudDisparityPx = 0;
  static constexpr int kMaxHudDisparityPx = 200;

  /// |θ| at which an arm's indicator and the plots warn, degrees (the
  /// instrument's limit, 45° for the ArtiSential, stays the profile's).
  double warning_band_deg = 40.0;
  /// Keys a USB foot switch (or a person) presses for the pedals; held = pressed.
  QKeySequence clutch_key{Qt::Key_F6};
  QKeySequence operator_present_key{Qt::Key_F5};
  QKeySequence camera_key{Qt::Key_F7};

  /// QScreen::name() of the head-mounted display ("HDMI-1"); empty = the
  /// primary screen. A station's wiring, hence a preference, not the file.
  QString hmd_screen;
  /// How the display takes side by side (the GOOVIS G3 Max takes either).
  lapsurgie::video::SbsMode hmd_sbs_mode = lapsurgie::video::SbsMode::full;
  /// The HUD's disparity as the eye sees it, display pixels (0 = at the
  /// screen's depth); video::hud_disparity() turns it into offsets.
  int hud_disparity_px = 8;

  /// Refuses a band outside 1–89°, keys that are empty, have more than one
  /// key or modifiers, or are shared by two pedals, and a HUD disparity
  /// outside 0–200 px. The message names the preference and the rule.
  [[nodiscard]] std::optional<QString> validate() const;

  /// Reads "plots/warning_band_deg", "pedals/clutch_key", …, "hmd/screen",
  /// "hmd/sbs_mode" ("full" / "half"), "hmd/hud_disparity_px"; a stored
  /// value that fails validate() or is not a known word or a number is
  /// ignored (all defaults), with the reason in `warning`.
  static Preferences load(QSettings& settings, QString* warning = nullptr);
  void save(QSettings& settings) const;
};

/// Where the user's console configuration lives: $XDG_CONFIG_HOME (or
/// ~/.config)/lapsurgie-console/console.json.
QString user_config_path();

}  // namespace lapsurgie::ui
