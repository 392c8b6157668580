#pragma once
// The Arms panel: one column per arm (left | right) that an operator reads
// from a metre away: the supervisor's state as a word on a coloured band,
// the passive angles against the instrument's limit, insertion, the inverse
// mapping's status, tracking error, jaw and orientation mode. The mapping
// from telemetry to what is shown is arm_display(), a plain function.

#include <QColor>
#include <QFrame>
#include <QLocale>
#include <QObject>
#include <QString>
#include <QWidget>
#include <array>
#include <optional>

#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/teleop/telemetry.hpp"

class QLabel;

namespace lapsurgie::ui {

struct TelemetryBatch;

namespace theta_levels {
Q_NAMESPACE
/// How close a passive angle is to the instrument's mechanical limit.
enum class ThetaLevel {
  normal,   ///< |θ| below the warning band
  warning,  ///< |θ| ≥ warning band: near the limit
  limit,    ///< |θ| ≥ θmax − 0.05°: at the limit
};
Q_ENUM_NS(ThetaLevel)
}  // namespace theta_levels
using theta_levels::ThetaLevel;

/// |θ| within this of θmax counts as at the limit (the solver clamps to θmax).
inline constexpr double kThetaLimitMarginDeg = 0.05;

/// The level of one angle; a non-finite angle counts as at the limit.
ThetaLevel theta_level(double theta_rad, double theta_max_rad, double warning_rad);
/// "normal", "near limit", "AT LIMIT".
QString theta_level_text(ThetaLevel level);
/// "DISABLED", "READY", "ENGAGED", "CLUTCHED", "FAULT".
QString arm_state_text(teleop::ArmState state);
/// Background of the state band, one distinct colour per state.
QColor arm_state_background(teleop::ArmState state);
/// Text colour readable on arm_state_background(state).
QColor arm_state_foreground(teleop::ArmState state);

struct ThetaDisplay {
  QString value_text;  ///< degrees, one decimal: "12.3°"
  ThetaLevel level = ThetaLevel::normal;
  QString level_text;
};

/// What one arm's column shows, derived from one cycle's telemetry.
struct ArmDisplay {
  teleop::ArmState state = teleop::ArmState::disabled;
  QString state_text;
  QColor state_background;
  QColor state_foreground;
  ThetaDisplay theta1;
  ThetaDisplay theta2;
  ThetaLevel theta_level = ThetaLevel::normal;  ///< the worse of θ1, θ2
  QString insertion_text;    ///< "123.4 mm"
  QString inverse_text;      ///< kinematics::to_string of the status, "—" when none ran
  QString tracking_text;     ///< "0.52 mm, 0.3°", "—" when not valid
  QString jaw_text;          ///< "30.0°"
  QString orientation_text;  ///< "relative", "absolute", "waiting for alignment"
};

ArmDisplay arm_display(const teleop::ArmTelemetry& arm, double theta_max_rad, double warning_rad,
                       const QLocale& locale = QLocale());

/// One arm's column of the Arms panel.
class ArmColumn : public QFrame {
  Q_OBJECT
  Q_PROPERTY(QString stateText READ stateText NOTIFY displayChanged)
  Q_PROPERTY(QColor stateColor READ stateColor NOTIFY displayChanged)
  Q_PROPERTY(lapsurgie::ui::theta_levels::ThetaLevel thetaLevel READ thetaLevel NOTIFY displayChanged)
  /// "normal" / "warning" / "limit", for stylesheet selectors.
  Q_PROPERTY(QString thetaLevelName READ thetaLevelName NOTIFY displayChanged)

 public:
  explicit ArmColumn(teleop::Arm arm, QWidget* parent = nullptr);

  void showDisplay(const ArmDisplay& display);

  [[nodiscard]] teleop::Arm arm() const { return arm_; }
  [[nodiscard]] QString stateText() const { return display_.state_text; }
  [[nodiscard]] QColor stateColor() const { return display_.state_background; }
  [[nodiscard]] ThetaLevel thetaLevel() const { return display_.theta_level; }
  [[nodiscard]] QString thetaLevelName() const;
  /// The text shown for θ1 / θ2 (value and level), for tests.
  [[nodiscard]] QString thetaText(int which) const;
  [[nodiscard]] const ArmDisplay& display() const { return display_; }

 signals:
  void displayChanged();

 private:
  void show_theta(QLabel* value, QLabel* level, const ThetaDisplay& theta, const ThetaDisplay& before);

  teleop::Arm arm_;
  ArmDisplay display_;
  bool shown_once_ = false;
  QLabel* state_label_;
  QLabel* theta1_value_;
  QLabel* theta1_level_;
  QLabel* theta2_value_;
  QLabel* theta2_level_;
  QLabel* insertion_;
  QLabel* inverse_;
  QLabel* tracking_;
  QLabel* jaw_;
  QLabel* orientation_;
};

class ArmsPanel : public QWidget {
  Q_OBJECT

 public:
  ArmsPanel(const teleop::TeleopConfig& config, double warning_band_deg, QWidget* parent = nullptr);

  [[nodiscard]] ArmColumn* column(teleop::Arm arm) const { return columns_[teleop::index_of(arm)]; }

 public slots:
  void showTelemetry(const lapsurgie::ui::TelemetryBatch& batch);
  void setWarningBand(double deg);

 private:
  void show_latest();

  std::array<double, 2> theta_max_rad_{};
  double warning_rad_;
  std::array<ArmColumn*, 2> columns_{};
  std::optional<teleop::TelemetryRecord> latest_;
};

}  // namespace lapsurgie::ui
