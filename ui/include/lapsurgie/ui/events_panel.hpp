#pragma once
// The Events panel: the supervisor's events as a table (newest at the
// bottom, bounded history), latching faults marked with a word and colour,
// the arms currently in fault with their last latching message, and the
// operator's explicit "Acknowledge faults". The supervisor decides whether
// an acknowledge clears anything; its answer arrives as an event here.

#include <QString>
#include <QWidget>
#include <array>
#include <optional>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/teleop/types.hpp"

class QLabel;
class QPushButton;
class QStandardItemModel;
class QTableView;

namespace lapsurgie::ui {

struct TelemetryBatch;

/// Which arms are in fault and why, from telemetry and latching events.
class ActiveFaults {
 public:
  void on_event(const teleop::Event& event);
  /// The arms' states from the newest record.
  void on_states(const std::array<teleop::ArmState, 2>& states, bool any_fault_latched);
  [[nodiscard]] bool any() const;
  /// One line per arm in fault ("left: <last latching message>"), "None" without.
  [[nodiscard]] QString text() const;

 private:
  std::array<bool, 2> in_fault_{};
  bool any_latched_ = false;
  bool console_latched_ = false;  ///< latched with no arm in fault: a console-wide fault
  std::array<std::optional<QString>, 2> message_;
  std::optional<QString> console_message_;
};

class EventsPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kMaxRows = 2000;
  enum Column { arrival_column, loop_time_column, arm_column, kind_column, name_column, message_column };

  explicit EventsPanel(devices::ConsoleControl& control, QWidget* parent = nullptr);

  [[nodiscard]] int rowCount() const;
  /// The text of a cell (row 0 is the oldest kept), for tests.
  [[nodiscard]] QString cellText(int row, int column) const;
  [[nodiscard]] QPushButton* acknowledgeButton() const { return acknowledge_; }
  [[nodiscard]] QString activeFaultsText() const;
  /// The supervisor's last answer to an acknowledge ("" before one).
  [[nodiscard]] QString acknowledgeResultText() const;

 public slots:
  void addEvent(const lapsurgie::teleop::Event& event);
  void showTelemetry(const lapsurgie::ui::TelemetryBatch& batch);

 private:
  void show_faults();

  devices::ConsoleControl& control_;
  QStandardItemModel* model_;
  QTableView* table_;
  QLabel* active_faults_;
  QLabel* acknowledge_result_;
  QPushButton* acknowledge_;
  std::optional<double> session_start_;  ///< loop time of the first telemetry seen
  ActiveFaults faults_;
};

}  // namespace lapsurgie::ui
