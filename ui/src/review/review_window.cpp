#include "lapsurgie/ui/review/review_window.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSplitter>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "../display_format.hpp"
#include "lapsurgie/ui/arms_panel.hpp"
#include "review_chart.hpp"
#include "review_frame.hpp"

namespace lapsurgie::ui::review {

namespace {

constexpr int kTickMs = 30;  // playback steps (≈ 33 Hz)
const QSize kDefaultFrameSize{1280, 360};

QString arm_key(teleop::Arm arm) { return QString::fromLatin1(teleop::to_string(arm).data()); }

QString seconds_text(const QLocale& locale, double seconds) { return ui::detail::fixed(locale, seconds, 3); }

}  // namespace

ReviewWindow::ReviewWindow(devices::recording::Recording recording, VideoOpener open_video, ReviewOptions options,
                           QWidget* parent)
    : QWidget(parent),
      recording_(std::move(recording)),
      options_(options),
      frames_(std::make_unique<RecordedFrames>(recording_.directory, std::move(open_video))),
      clock_(std::make_unique<QElapsedTimer>()),
      events_(review_events(recording_)),
      unsecured_(unsecured_link(recording_)),
      timer_(new QTimer(this)) {
  setObjectName(QStringLiteral("reviewWindow"));
  setWindowFlag(Qt::Window);  // its own window also when the console's main window owns it
  setWindowTitle(tr("Review — %1").arg(QString::fromStdString(recording_.directory.filename().string())));
  timer_->setInterval(kTickMs);
  connect(timer_, &QTimer::timeout, this, &ReviewWindow::tick);
  build();
  fill_events();
  for (ReviewChart* chart : charts_) chart->set_data(recording_);
  show_time();
}

ReviewWindow::~ReviewWindow() = default;

double ReviewWindow::duration() const {
  return static_cast<double>(std::max<std::int64_t>(0, recording_.end_wall_ns() - recording_.start_wall_ns())) * 1e-9;
}

double ReviewWindow::currentTime() const { return static_cast<double>(offset_ns_) * 1e-9; }

std::int64_t ReviewWindow::wall_at(double seconds) const {
  return recording_.start_wall_ns() + static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

void ReviewWindow::build() {
  notice_ = new QLabel(this);
  notice_->setObjectName(QStringLiteral("reviewNotice"));
  notice_->setWordWrap(true);
  notice_->setTextFormat(Qt::PlainText);
  notice_->setStyleSheet(QStringLiteral("QLabel { background: #fff4e5; color: #8a4b00; padding: 4px; }"));
  QStringList problems;
  for (const std::string& problem : recording_.problems) problems << QString::fromStdString(problem);
  if (recording_.undecodable > 0) {
    problems.prepend(tr("%n message(s) did not decode", nullptr, static_cast<int>(recording_.undecodable)));
  }
  if (recording_.cycles.empty()) problems << tr("no telemetry: nothing to plot");
  notice_->setText(problems.join(QLatin1Char('\n')));
  notice_->setVisible(!problems.isEmpty());

  frame_view_ = new FrameView(this);
  frame_view_->setObjectName(QStringLiteral("reviewFrame"));
  events_list_ = new QListWidget(this);
  events_list_->setObjectName(QStringLiteral("reviewEvents"));
  events_list_->setSelectionMode(QAbstractItemView::SingleSelection);
  events_list_->setMinimumWidth(24 * fontMetrics().height());
  const auto go_to_event = [this](QListWidgetItem* item) {
    const auto index = static_cast<std::size_t>(events_list_->row(item));
    if (index < events_.size()) {
      setCurrentTime(static_cast<double>(events_[index].wall_ns - recording_.start_wall_ns()) * 1e-9);
    }
  };
  connect(events_list_, &QListWidget::itemClicked, this, go_to_event);
  connect(events_list_, &QListWidget::itemActivated, this, go_to_event);  // Enter on the keyboard
  auto* top = new QSplitter(Qt::Horizontal, this);
  top->addWidget(frame_view_);
  top->addWidget(events_list_);
  top->setStretchFactor(0, 3);
  top->setStretchFactor(1, 2);

  auto* arms_row = new QHBoxLayout;
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    state_labels_[i] = new QLabel(this);
    state_labels_[i]->setObjectName(QStringLiteral("reviewState.%1").arg(arm_key(arm)));
    state_labels_[i]->setAlignment(Qt::AlignCenter);
    state_labels_[i]->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("R  CLUTCHED")) + 16);
    value_labels_[i] = new QLabel(this);
    value_labels_[i]->setObjectName(QStringLiteral("reviewValues.%1").arg(arm_key(arm)));
    value_labels_[i]->setTextFormat(Qt::PlainText);
    arms_row->addWidget(state_labels_[i]);
    arms_row->addWidget(value_labels_[i], 1);
  }

  plots_ = new QWidget(this);
  plots_->setObjectName(QStringLiteral("reviewPlots"));
  auto* plots_layout = new QHBoxLayout(plots_);
  plots_layout->setContentsMargins(0, 0, 0, 0);
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    charts_[i] = new ReviewChart(arm, options_.theta_max_rad[i], options_.warning_band_deg, plots_);
    connect(charts_[i], &ReviewChart::timeClicked, this, &ReviewWindow::setCurrentTime);
    plots_layout->addWidget(charts_[i]);
  }

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(notice_);
  layout->addWidget(top, 3);
  layout->addLayout(arms_row);
  layout->addWidget(plots_, 2);
  layout->addWidget(build_transport());
  layout->addWidget(build_range_row());
}

QWidget* ReviewWindow::build_transport() {
  auto* row = new QWidget(this);
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  play_ = new QPushButton(tr("Play"), row);
  play_->setObjectName(QStringLiteral("reviewPlay"));
  play_->setCheckable(true);
  play_->setShortcut(Qt::Key_Space);
  connect(play_, &QPushButton::toggled, this, &ReviewWindow::setPlaying);
  speed_box_ = new QComboBox(row);
  speed_box_->setObjectName(QStringLiteral("reviewSpeed"));
  for (double speed : kSpeeds) speed_box_->addItem(QStringLiteral("%1×").arg(locale().toString(speed)), speed);
  speed_box_->setCurrentIndex(2);
  connect(speed_box_, &QComboBox::currentIndexChanged, this,
          [this](int index) { setSpeed(speed_box_->itemData(index).toDouble()); });
  slider_ = new QSlider(Qt::Horizontal, row);
  slider_->setObjectName(QStringLiteral("reviewTimeline"));
  slider_->setRange(0, static_cast<int>(std::min(duration() * 1000.0, 2.0e9)));
  slider_->setPageStep(1000);
  connect(slider_, &QSlider::valueChanged, this, [this](int ms) { setCurrentTime(ms / 1000.0); });
  time_label_ = new QLabel(row);
  time_label_->setObjectName(QStringLiteral("reviewTime"));
  time_label_->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("00000.000 s / 00000.000 s")));
  layout->addWidget(play_);
  layout->addWidget(speed_box_);
  layout->addWidget(slider_, 1);
  layout->addWidget(time_label_);
  return row;
}

QWidget* ReviewWindow::build_range_row() {
  auto* row = new QWidget(this);
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  const auto spin = [&](const char* name, double value) {
    auto* box = new QDoubleSpinBox(row);
    box->setObjectName(QString::fromLatin1(name));
    box->setDecimals(3);
    box->setRange(0.0, duration());
    box->setSuffix(QStringLiteral(" s"));
    box->setValue(value);
    connect(box, &QDoubleSpinBox::editingFinished, this, &ReviewWindow::range_edited);
    return box;
  };
  range_from_ = spin("reviewRangeFrom", 0.0);
  range_to_ = spin("reviewRangeTo", duration());
  auto* whole = new QPushButton(tr("Whole recording"), row);
  connect(whole, &QPushButton::clicked, this, [this] { setRange(0.0, duration()); });
  auto* csv = new QPushButton(tr("Export CSV…"), row);
  csv->setObjectName(QStringLiteral("reviewExportCsv"));
  connect(csv, &QPushButton::clicked, this, &ReviewWindow::choose_csv_file);
  auto* png = new QPushButton(tr("Export PNG…"), row);
  png->setObjectName(QStringLiteral("reviewExportPng"));
  connect(png, &QPushButton::clicked, this, &ReviewWindow::choose_png_file);
  layout->addWidget(new QLabel(tr("Range from"), row));
  layout->addWidget(range_from_);
  layout->addWidget(new QLabel(tr("to"), row));
  layout->addWidget(range_to_);
  layout->addWidget(whole);
  layout->addStretch(1);
  layout->addWidget(csv);
  layout->addWidget(png);
  return row;
}

void ReviewWindow::fill_events() {
  const QLocale locale = this->locale();
  for (const ReviewEvent& event : events_) {
    const double t = static_cast<double>(event.wall_ns - recording_.start_wall_ns()) * 1e-9;
    auto* item = new QListWidgetItem(
        QStringLiteral("%1 s  [%2]  %3").arg(seconds_text(locale, t), event.kind, event.text), events_list_);
    item->setToolTip(event.text);
    if (event.fault) item->setForeground(arm_state_background(teleop::ArmState::fault));
  }
}

void ReviewWindow::setCurrentTime(double seconds) {
  if (!std::isfinite(seconds)) return;
  const auto ns = static_cast<std::int64_t>(std::llround(std::clamp(seconds, 0.0, duration()) * 1e9));
  if (ns == offset_ns_ && shown_) return;
  offset_ns_ = ns;
  show_time();
}

void ReviewWindow::setPlaying(bool playing) {
  // Play at the end: again from the start.
  if (playing && offset_ns_ >= wall_at(duration()) - recording_.start_wall_ns()) setCurrentTime(0.0);
  if (playing == playing_) return;
  playing_ = playing;
  {
    const QSignalBlocker blocker(play_);
    play_->setChecked(playing);
  }
  play_->setText(playing ? tr("Pause") : tr("Play"));
  if (playing) {
    clock_->start();
    timer_->start();
  } else {
    timer_->stop();
  }
  emit playingChanged(playing);
}

void ReviewWindow::setSpeed(double speed) {
  const auto found = std::find(kSpeeds.begin(), kSpeeds.end(), speed);
  if (found == kSpeeds.end()) return;
  speed_ = speed;
  const QSignalBlocker blocker(speed_box_);
  speed_box_->setCurrentIndex(static_cast<int>(std::distance(kSpeeds.begin(), found)));
}

void ReviewWindow::tick() {
  // The wall clock's elapsed time, not the timer's count: a late tick still moves the right amount.
  const double elapsed = static_cast<double>(clock_->restart()) * 1e-3;
  const double next = currentTime() + elapsed * speed_;
  setCurrentTime(next);
  if (next >= duration()) setPlaying(false);
}

void ReviewWindow::show_time() {
  const std::int64_t wall = recording_.start_wall_ns() + offset_ns_;
  cycle_ = cycle_index_at(recording_, wall);
  if (!cycle_ && !recording_.cycles.empty()) cycle_ = 0;  // before the first cycle: its state
  frame_ = frame_index_at(recording_, wall);
  const double t = currentTime();
  {
    const QSignalBlocker blocker(slider_);
    slider_->setValue(static_cast<int>(std::lround(t * 1000.0)));
  }
  time_label_->setText(tr("%1 s / %2 s").arg(seconds_text(locale(), t), seconds_text(locale(), duration())));
  for (ReviewChart* chart : charts_) chart->set_cursor(t);
  show_arms();
  show_frame();
  show_events();
  shown_ = true;
  emit currentTimeChanged(t);
}

void ReviewWindow::show_arms() {
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    const QString side = arm == teleop::Arm::left ? tr("L") : tr("R");
    if (!cycle_) {
      state_labels_[i]->setText(side + QStringLiteral("  ") + ui::detail::kNoValue);
      value_labels_[i]->setText(QString());
      continue;
    }
    const teleop::ArmTelemetry& telemetry = recording_.cycles[*cycle_].record.arms[i];
    const ArmDisplay display = arm_display(telemetry, options_.theta_max_rad[i],
                                           options_.warning_band_deg * M_PI / 180.0, locale());
    state_labels_[i]->setText(side + QStringLiteral("  ") + display.state_text);
    state_labels_[i]->setStyleSheet(
        QStringLiteral("QLabel { background: %1; color: %2; font-weight: bold; padding: 2px 6px; }")
            .arg(display.state_background.name(), display.state_foreground.name()));
    value_labels_[i]->setText(tr("θ1 %1 %2 · θ2 %3 %4 · ins. %5 · jaw %6 · IK %7")
                                  .arg(display.theta1.value_text, display.theta1.level_text, display.theta2.value_text,
                                       display.theta2.level_text, display.insertion_text, display.jaw_text,
                                       display.inverse_text));
  }
}

void ReviewWindow::show_frame() {
  std::optional<std::size_t> shown = frame_;
  if (frame_ && decoded_frame_ != frame_) {
    auto image = frames_->decode(recording_.video_frames[*frame_]);
    decoded_frame_ = frame_;
    decoded_image_ = image ? std::move(image).value() : QImage();
    video_problem_ = image ? QString() : QString::fromStdString(image.error().message);
  }
  if (!frame_) {
    decoded_frame_.reset();
    decoded_image_ = QImage();
  }
  video::HudVideo video = hud_video_at(recording_, recording_.start_wall_ns() + offset_ns_, frame_);
  if (frame_ && decoded_image_.isNull()) {
    // The file did not give the frame: no picture to show, and why.
    shown.reset();
    video.summary.last_presented_age = -1.0;
    video.source_problem = video_problem_;
  }
  video::HudState state;
  if (cycle_) {
    const auto& record = recording_.cycles[*cycle_].record;
    state = video::hud_state_from(record, options_.theta_max_rad, options_.warning_band_deg * M_PI / 180.0,
                                  faults_at(recording_, *cycle_));
  }
  state.unsecured_link = unsecured_;
  QSize size = kDefaultFrameSize;
  if (!recording_.video_frames.empty() && recording_.video_frames.front().eye_width > 0) {
    size = QSize(2 * recording_.video_frames.front().eye_width, recording_.video_frames.front().eye_height);
  }
  frame_view_->set_image(
      compose_review_frame(shown ? decoded_image_ : QImage(), size, state, video, font(), &hud_texts_));
  frame_view_->setToolTip(video_problem_);
}

void ReviewWindow::show_events() {
  const auto previous = event_;
  event_ = event_index_at(events_, recording_.start_wall_ns() + offset_ns_);
  if (previous == event_) return;
  // Bold on a tinted band: the current one, whatever the list's own selection.
  const auto mark = [this](std::optional<std::size_t> index, bool current) {
    if (!index) return;
    QListWidgetItem* item = events_list_->item(static_cast<int>(*index));
    QFont font = item->font();
    font.setBold(current);
    item->setFont(font);
    item->setBackground(current ? QBrush(QColor(0xff, 0xf0, 0xb3)) : QBrush());
  };
  mark(previous, false);
  mark(event_, true);
  const QSignalBlocker blocker(events_list_);
  if (event_) {
    events_list_->setCurrentRow(static_cast<int>(*event_));
    events_list_->scrollToItem(events_list_->currentItem());
  } else {
    events_list_->clearSelection();
  }
}

const QImage& ReviewWindow::shownImage() const { return frame_view_->image(); }

QString ReviewWindow::armStateText(teleop::Arm arm) const { return state_labels_[teleop::index_of(arm)]->text(); }
QString ReviewWindow::armValuesText(teleop::Arm arm) const { return value_labels_[teleop::index_of(arm)]->text(); }
double ReviewWindow::cursorTime(teleop::Arm arm) const { return charts_[teleop::index_of(arm)]->cursor_time(); }
QString ReviewWindow::noticeText() const { return notice_->isVisible() ? notice_->text() : QString(); }

std::pair<double, double> ReviewWindow::range() const { return {range_from_->value(), range_to_->value()}; }

void ReviewWindow::setRange(double from_s, double to_s) {
  {
    const QSignalBlocker from_blocker(range_from_);
    const QSignalBlocker to_blocker(range_to_);
    range_from_->setValue(std::min(from_s, to_s));
    range_to_->setValue(std::max(from_s, to_s));
  }
  for (ReviewChart* chart : charts_) chart->set_range(range_from_->value(), range_to_->value());
}

void ReviewWindow::range_edited() { setRange(range_from_->value(), range_to_->value()); }

}  // namespace lapsurgie::ui::review
