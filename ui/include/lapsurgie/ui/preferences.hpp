#pragma once
// The console's own preferences (not the teleoperation configuration, which
// is a file shared with the headless console): the plots' warning band and
// the keyboard stand-ins of the foot pedals. Kept in QSettings; read once
// at start and changed through the settings dialog.

#include <QKeySequence>
#include <QString>
#include <optional>

class QSettings;

namespace lapsurgie::ui {

struct Preferences {
  /// |θ| at which an arm's indicator and the plots warn, degrees (the
  /// instrument's limit, 45° for the ArtiSential, stays the profile's).
  double warning_band_deg = 40.0;
  /// Keys a USB foot switch (or a person) presses for the pedals; held = pressed.
  QKeySequence clutch_key{Qt::Key_F6};
  QKeySequence operator_present_key{Qt::Key_F5};
  QKeySequence camera_key{Qt::Key_F7};

  /// Refuses a band outside 1–89° and keys that are empty, have more than
  /// one key or modifiers, or are shared by two pedals. The message names
  /// the preference and the rule.
  [[nodiscard]] std::optional<QString> validate() const;

  /// Reads "plots/warning_band_deg", "pedals/clutch_key", …; a stored value
  /// that fails validate() is ignored (defaults), with the reason in `warning`.
  static Preferences load(QSettings& settings, QString* warning = nullptr);
  void save(QSettings& settings) const;
};

/// Where the user's console configuration lives: $XDG_CONFIG_HOME (or
/// ~/.config)/lapsurgie-console/console.json.
QString user_config_path();

}  // namespace lapsurgie::ui
