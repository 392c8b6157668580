#pragma once
// The review window (docs/recording.md "Review"): a recording opened again,
// without a robot, on one timeline from the recording's start to its end —
// a scrubber, play/pause at 0.25–4×, the time; each arm's θ1, θ2 and
// insertion over the recording with a cursor at the time; the journal's and
// the task's events (a click moves the time there, the current one is
// selected); the recorded video frame at the time with the HUD as the
// surgeon saw it (FROZEN / NO VIDEO when no frame came within 0.5 s); the
// arms' states at the time; and export of a time range as CSV (every cycle)
// and PNG (the plots as shown). It only presents the Recording it is given.

#include <QImage>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/devices/video/recorded_video.hpp"
#include "lapsurgie/ui/review/review_timeline.hpp"

class QComboBox;
class QDoubleSpinBox;
class QElapsedTimer;
class QLabel;
class QListWidget;
class QListWidgetItem;
class QPushButton;
class QSlider;
class QTimer;

namespace lapsurgie::ui::review {

class FrameView;
class RecordedFrames;
class ReviewChart;

/// Opens a recorded video file (the application: RecordedVideo::open).
using VideoOpener =
    std::function<Expected<std::unique_ptr<devices::video::RecordedVideo>>(const std::filesystem::path& file)>;

struct ReviewOptions {
  std::array<double, 2> theta_max_rad{0.7853981633974483, 0.7853981633974483};  ///< per arm; 45°
  double warning_band_deg = 40.0;
};

class ReviewWindow : public QWidget {
  Q_OBJECT

 public:
  static constexpr std::array<double, 5> kSpeeds{0.25, 0.5, 1.0, 2.0, 4.0};

  /// `open_video` reads the recording's video files (the application gives
  /// RecordedVideo::open; null: the picture says NO VIDEO). A parent only
  /// owns it: it is a window of its own.
  ReviewWindow(devices::recording::Recording recording, VideoOpener open_video, ReviewOptions options = {},
               QWidget* parent = nullptr);
  ~ReviewWindow() override;

  [[nodiscard]] const devices::recording::Recording& recording() const { return recording_; }
  [[nodiscard]] double duration() const;     ///< s
  [[nodiscard]] double currentTime() const;  ///< s since the recording's start
  [[nodiscard]] bool playing() const { return playing_; }
  [[nodiscard]] double speed() const { return speed_; }

  /// What is shown at the current time (for tests and the lead's checks).
  [[nodiscard]] std::optional<std::size_t> currentCycle() const { return cycle_; }
  [[nodiscard]] std::optional<std::size_t> shownFrame() const { return frame_; }
  [[nodiscard]] const QImage& shownImage() const;  ///< the frame with its HUD, unscaled
  [[nodiscard]] const QStringList& hudTexts() const { return hud_texts_; }  ///< the left eye's
  [[nodiscard]] QString armStateText(teleop::Arm arm) const;
  [[nodiscard]] QString armValuesText(teleop::Arm arm) const;
  [[nodiscard]] double cursorTime(teleop::Arm arm) const;
  [[nodiscard]] std::optional<std::size_t> currentEvent() const { return event_; }
  [[nodiscard]] const std::vector<ReviewEvent>& events() const { return events_; }
  [[nodiscard]] QString noticeText() const;

  /// The range shown in the plots and exported, s since the start.
  [[nodiscard]] std::pair<double, double> range() const;
  void setRange(double from_s, double to_s);
  /// Every cycle in the range (review_csv).
  bool exportCsv(const QString& path, QString* error) const;
  /// The plots as shown.
  bool exportPng(const QString& path, QString* error) const;

 public slots:
  void setCurrentTime(double seconds);
  void setPlaying(bool playing);
  void setSpeed(double speed);

 signals:
  void currentTimeChanged(double seconds);
  void playingChanged(bool playing);

 private:
  void build();
  QWidget* build_transport();
  QWidget* build_range_row();
  void fill_events();
  void tick();
  void show_time();
  void show_arms();
  void show_frame();
  void show_events();
  void range_edited();
  void choose_csv_file();
  void choose_png_file();
  [[nodiscard]] std::int64_t wall_at(double seconds) const;

  devices::recording::Recording recording_;
  ReviewOptions options_;
  std::unique_ptr<RecordedFrames> frames_;
  std::unique_ptr<QElapsedTimer> clock_;
  std::vector<ReviewEvent> events_;
  bool unsecured_ = false;
  std::int64_t offset_ns_ = 0;  ///< the current time since the start
  bool shown_ = false;          ///< show_time() ran once
  bool playing_ = false;
  double speed_ = 1.0;
  std::optional<std::size_t> cycle_, frame_, event_;
  std::optional<std::size_t> decoded_frame_;  ///< the frame in decoded_image_
  QImage decoded_image_;
  QString video_problem_;
  QStringList hud_texts_;
  QTimer* timer_;
  QSlider* slider_ = nullptr;
  QPushButton* play_ = nullptr;
  QComboBox* speed_box_ = nullptr;
  QLabel* time_label_ = nullptr;
  QLabel* notice_ = nullptr;
  FrameView* frame_view_ = nullptr;
  QListWidget* events_list_ = nullptr;
  std::array<QLabel*, 2> state_labels_{};
  std::array<QLabel*, 2> value_labels_{};
  std::array<ReviewChart*, 2> charts_{};
  QWidget* plots_ = nullptr;
  QDoubleSpinBox* range_from_ = nullptr;
  QDoubleSpinBox* range_to_ = nullptr;
};

}  // namespace lapsurgie::ui::review
