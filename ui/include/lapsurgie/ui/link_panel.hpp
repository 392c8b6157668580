#pragma once
// The Link panel: is the console connected and keeping time? Per arm the
// robot link and master freshness with their ages, the loop's measured rate
// and lateness over the last second against its configuration, missed
// deadlines, the robot's operating state, and the transport's own counters
// (ConsoleControl::link_status(), read a few times a second). The figures
// are computed by LinkFigures, a plain class.

#include <QElapsedTimer>
#include <QLocale>
#include <QString>
#include <QWidget>
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "lapsurgie/devices/console_control.hpp"
#include "lapsurgie/teleop/telemetry.hpp"

class QLabel;

namespace lapsurgie::ui {

struct TelemetryBatch;

/// Loop rate and lateness over a sliding window of the records' loop time.
class LinkFigures {
 public:
  explicit LinkFigures(double window_s = 1.0) : window_s_(window_s) {}

  /// Records oldest first. A record older than the newest seen (a new
  /// session) starts the window afresh.
  void add(const teleop::TelemetryRecord& record);
  void add(const std::vector<teleop::TelemetryRecord>& records);

  /// Cycles per second of loop time across the window (cycle counters, so
  /// records the GUI lost still count); none with fewer than two records.
  [[nodiscard]] std::optional<double> loop_rate_hz() const;
  /// 99th percentile (nearest rank) of the window's lateness, s; none when empty.
  [[nodiscard]] std::optional<double> lateness_p99_s() const;
  [[nodiscard]] std::size_t window_size() const { return window_.size(); }
  [[nodiscard]] const std::optional<teleop::TelemetryRecord>& latest() const { return latest_; }

 private:
  struct Sample {
    double t;
    std::uint64_t cycle;
    double lateness;
  };
  double window_s_;
  std::deque<Sample> window_;
  std::optional<teleop::TelemetryRecord> latest_;
};

/// "up · 3 ms", "DOWN · 120 ms", "DOWN · no sample yet".
QString robot_link_text(const teleop::ArmTelemetry& arm, const QLocale& locale = QLocale());
/// "fresh · 2 ms", "STALE · 40 ms", "STALE · no sample yet".
QString master_text(const teleop::ArmTelemetry& arm, const QLocale& locale = QLocale());

class LinkPanel : public QWidget {
  Q_OBJECT

 public:
  /// link_status() is read at most this often.
  static constexpr int kStatusPeriodMs = 250;

  explicit LinkPanel(devices::ConsoleControl& control, QWidget* parent = nullptr);

  [[nodiscard]] const LinkFigures& figures() const { return figures_; }
  /// The text of a field by its objectName ("loopRateValue", …), for tests.
  [[nodiscard]] QString fieldText(const QString& object_name) const;

 public slots:
  void showTelemetry(const lapsurgie::ui::TelemetryBatch& batch);
  /// Reads link_status() now and shows it.
  void refreshLinkStatus();

 private:
  QLabel* add_field(const QString& caption, const QString& object_name, int row, int column = 1);
  void show_figures();

  devices::ConsoleControl& control_;
  LinkFigures figures_;
  devices::LinkStatus status_;
  QElapsedTimer since_status_;
  std::array<QLabel*, 2> robot_link_{};
  std::array<QLabel*, 2> master_{};
  QLabel* loop_rate_ = nullptr;
  QLabel* lateness_ = nullptr;
  QLabel* missed_ = nullptr;
  QLabel* robot_state_ = nullptr;
  QLabel* domain_ = nullptr;
  QLabel* masters_ = nullptr;
  QLabel* rejected_ = nullptr;
  QLabel* measured_deadlines_ = nullptr;
  QLabel* gui_lost_ = nullptr;
  std::uint64_t gui_lost_total_ = 0;
};

}  // namespace lapsurgie::ui
