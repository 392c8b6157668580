#pragma once
// The Robot panel: the Unitree G1 through lapsurgie-g1-bridge (docs/g1.md).
// On top the bridge's phase as a word on a colour with its counters, then
// one column per arm (FOLLOWING / HOLDING and why, the IK's answer, each of
// the 7 joints as a bar against its URDF limits), and the operator's two
// requests to the bridge: release the arms to the robot's own controller
// (confirmed first: that controller moves them) and take them over again.
// It only presents and forwards; the bridge decides. The mapping from the
// bridge's state to what is shown is robot_display(), a plain function.

#include <QString>
#include <QWidget>
#include <array>
#include <functional>
#include <optional>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/teleop/types.hpp"
#include "lapsurgie/ui/robot_display.hpp"

class QLabel;
class QPushButton;

namespace lapsurgie::ui {

struct TelemetryBatch;
namespace detail {
class RobotArmColumn;
}

class RobotPanel : public QWidget {
  Q_OBJECT
  Q_PROPERTY(QString phaseText READ phaseText NOTIFY displayChanged)
  /// tone_name() of the phase band.
  Q_PROPERTY(QString phaseTone READ phaseTone NOTIFY displayChanged)

 public:
  /// Asks the operator to confirm a release; true: go ahead. Injectable so
  /// tests need no modal dialog.
  using ReleaseConfirmer = std::function<bool(QWidget* parent)>;
  /// The default: a warning dialog whose default button is Cancel.
  static bool confirm_release_dialog(QWidget* parent);

  explicit RobotPanel(devices::ConsoleControl& control, QWidget* parent = nullptr);

  void setReleaseConfirmer(ReleaseConfirmer confirmer) { confirm_release_ = std::move(confirmer); }

  [[nodiscard]] const RobotDisplay& display() const { return display_; }
  [[nodiscard]] QString phaseText() const { return display_.bridge.phase_text; }
  [[nodiscard]] QString phaseTone() const { return tone_name(display_.bridge.phase_tone); }
  [[nodiscard]] QPushButton* releaseButton() const { return release_; }
  [[nodiscard]] QPushButton* takeOverButton() const { return take_over_; }
  /// The text of a label by its objectName ("phaseLabel", "leftModeLabel", …), for tests.
  [[nodiscard]] QString fieldText(const QString& object_name) const;
  /// The column of an arm (its bars are "<side>JointBar<i>", with properties).
  [[nodiscard]] QWidget* column(teleop::Arm arm) const;

 public slots:
  /// Reads bridge_state() and shows it, judging its age against the batch's newest record.
  void showTelemetry(const lapsurgie::ui::TelemetryBatch& batch);
  /// Reads bridge_state() now; `now`: the loop clock's newest time, if known.
  void refresh(std::optional<double> now);

 signals:
  void displayChanged();
  /// The first bridge state arrived (once), e.g. for the window to show this panel.
  void bridgeAppeared();

 private:
  QLabel* add_field(const QString& caption, const QString& object_name, int row);
  void request_release();
  void request_take_over();

  devices::ConsoleControl& control_;
  ReleaseConfirmer confirm_release_;
  RobotDisplay display_;
  std::optional<double> now_;
  bool shown_once_ = false;
  bool appeared_ = false;
  QLabel* phase_;
  QLabel* variant_ = nullptr;
  QLabel* weight_ = nullptr;
  QLabel* lowstate_age_ = nullptr;
  QLabel* lowstate_counts_ = nullptr;
  QLabel* commands_ = nullptr;
  QLabel* state_age_ = nullptr;
  QLabel* request_note_;
  QPushButton* release_;
  QPushButton* take_over_;
  std::array<detail::RobotArmColumn*, 2> columns_{};
};

}  // namespace lapsurgie::ui
