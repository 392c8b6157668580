#include "lapsurgie/ui/study/trial_panel.hpp"

#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

#include "lapsurgie/devices/task_event_source.hpp"
#include "lapsurgie/ui/study/study_session.hpp"

namespace lapsurgie::ui::study {

namespace {

QString text_of(std::string_view view) {
  return QString::fromUtf8(view.data(), static_cast<qsizetype>(view.size()));
}

QPushButton* button(const QString& text, const char* name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(QString::fromLatin1(name));
  b->setAutoDefault(false);  // Enter in the trial window must not save or stop by accident
  return b;
}

}  // namespace

TrialPanel::TrialPanel(StudySession& session, st::TrialRecorderSettings settings, QWidget* parent)
    : QWidget(parent), session_(session), settings_(std::move(settings)) {
  setObjectName(QStringLiteral("studyTrialPanel"));
  setFocusPolicy(Qt::StrongFocus);  // keys 1–6 reach it when a button has focus
  clock_.start();
  poll_timer_ = new QTimer(this);
  poll_timer_->setInterval(50);  // ~20 Hz: events are few; the timer label ticks separately
  connect(poll_timer_, &QTimer::timeout, this, &TrialPanel::poll);
  tick_timer_ = new QTimer(this);
  tick_timer_->setInterval(100);
  connect(tick_timer_, &QTimer::timeout, this, &TrialPanel::refresh);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(build_choice());
  pages_ = new QTabWidget(this);
  pages_->setObjectName(QStringLiteral("studyPages"));
  pages_->addTab(build_timed_page(), tr("Timed (simulator or keys)"));
  pages_->addTab(build_manual_page(), tr("By hand (dVRK, manual)"));
  layout->addWidget(pages_, 1);
  auto* save_row = new QHBoxLayout;
  QPushButton* save_button = button(tr("&Save trial"), "studySave", this);
  connect(save_button, &QPushButton::clicked, this, &TrialPanel::save);
  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("studyMessage"));
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  save_row->addWidget(save_button);
  save_row->addWidget(message_, 1);
  layout->addLayout(save_row);

  connect(&session_, &StudySession::changed, this, &TrialPanel::reload);
  new_trial();
  reload();
}

TrialPanel::~TrialPanel() = default;

QWidget* TrialPanel::build_choice() {
  auto* box = new QWidget(this);
  auto* form = new QFormLayout(box);
  participant_ = new QComboBox(box);
  participant_->setObjectName(QStringLiteral("studyParticipant"));
  platform_ = new QComboBox(box);
  platform_->setObjectName(QStringLiteral("studyPlatform"));
  kind_ = new QComboBox(box);
  kind_->setObjectName(QStringLiteral("studyKind"));
  kind_->addItem(tr("Training"), false);
  kind_->addItem(tr("Official"), true);
  number_ = new QSpinBox(box);
  number_->setObjectName(QStringLiteral("studyNumber"));
  number_->setRange(1, 999);
  form->addRow(tr("Participant"), participant_);
  form->addRow(tr("Platform (participant's order)"), platform_);
  form->addRow(tr("Kind"), kind_);
  form->addRow(tr("Trial number"), number_);
  connect(participant_, &QComboBox::currentIndexChanged, this, &TrialPanel::suggest_next);
  connect(platform_, &QComboBox::currentIndexChanged, this, [this] {
    // The simulator times the humanoid; the other platforms are typed in.
    show_page(platform() == st::Platform::humanoid ? timed_page : manual_page);
    if (auto next = session_.next_number(participant_->currentText().toStdString(), platform(), official())) {
      number_->setValue(next.value());
    }
  });
  connect(kind_, &QComboBox::currentIndexChanged, this, [this] {
    if (auto next = session_.next_number(participant_->currentText().toStdString(), platform(), official())) {
      number_->setValue(next.value());
    }
  });
  return box;
}

QWidget* TrialPanel::build_timed_page() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  timer_ = new QLabel(page);
  timer_->setObjectName(QStringLiteral("studyTimer"));
  QFont big = timer_->font();
  big.setPointSizeF(big.pointSizeF() * 4);
  big.setBold(true);
  timer_->setFont(big);
  timer_->setAlignment(Qt::AlignCenter);
  state_ = new QLabel(page);
  state_->setObjectName(QStringLiteral("studyState"));
  state_->setAlignment(Qt::AlignCenter);
  layout->addWidget(timer_);
  layout->addWidget(state_);

  auto* controls = new QHBoxLayout;
  QPushButton* start = button(tr("Start (F9)"), "studyStart", page);
  QPushButton* stop = button(tr("Stop (F10)"), "studyStop", page);
  QPushButton* undo = button(tr("Undo (Backspace)"), "studyUndo", page);
  QPushButton* again = button(tr("New trial"), "studyNewTrial", page);
  connect(start, &QPushButton::clicked, this, [this] { recorder_->start(); refresh(); });
  connect(stop, &QPushButton::clicked, this, [this] { recorder_->stop(); refresh(); });
  connect(undo, &QPushButton::clicked, this, [this] { recorder_->undo(); refresh(); });
  connect(again, &QPushButton::clicked, this, &TrialPanel::new_trial);
  rings_ = new QSpinBox(page);
  rings_->setObjectName(QStringLiteral("studyRingsToPlace"));
  rings_->setRange(1, 32);
  rings_->setValue(std::max(1, settings_.rings_to_place));
  rings_->setPrefix(tr("rings to place: "));
  connect(rings_, &QSpinBox::valueChanged, this, [this](int rings) {
    settings_.rings_to_place = rings;
    if (recorder_->state() == st::TrialState::idle) new_trial();
  });
  for (QWidget* w : {static_cast<QWidget*>(start), static_cast<QWidget*>(stop), static_cast<QWidget*>(undo),
                     static_cast<QWidget*>(again), static_cast<QWidget*>(rings_)}) {
    controls->addWidget(w);
  }
  layout->addLayout(controls);

  tallies_ = new QTableWidget(static_cast<int>(st::kErrorTypes.size()), 4, page);
  tallies_->setObjectName(QStringLiteral("studyTallies"));
  tallies_->setHorizontalHeaderLabels({tr("Key"), tr("Error"), tr("Weight"), tr("Count")});
  tallies_->verticalHeader()->hide();
  tallies_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  tallies_->setFocusPolicy(Qt::NoFocus);
  for (st::ErrorType type : st::kErrorTypes) {
    const int row = static_cast<int>(st::index_of(type));
    tallies_->setItem(row, 0, new QTableWidgetItem(QString::number(row + 1)));
    tallies_->setItem(row, 1, new QTableWidgetItem(text_of(st::label(type))));
    tallies_->setItem(row, 2, new QTableWidgetItem(QString::number(st::weight(type))));
    tallies_->setItem(row, 3, new QTableWidgetItem(QStringLiteral("0")));
  }
  tallies_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  layout->addWidget(tallies_);
  weighted_ = new QLabel(page);
  weighted_->setObjectName(QStringLiteral("studyWeighted"));
  layout->addWidget(weighted_);

  layout->addWidget(new QLabel(tr("Suggested by the simulator:"), page));
  suggestions_ = new QListWidget(page);
  suggestions_->setObjectName(QStringLiteral("studySuggestions"));
  layout->addWidget(suggestions_);
  auto* verdict = new QHBoxLayout;
  QPushButton* confirm = button(tr("Confirm"), "studyConfirm", page);
  QPushButton* dismiss = button(tr("Dismiss"), "studyDismiss", page);
  connect(confirm, &QPushButton::clicked, this, &TrialPanel::confirm_selected);
  connect(dismiss, &QPushButton::clicked, this, &TrialPanel::dismiss_selected);
  verdict->addWidget(confirm);
  verdict->addWidget(dismiss);
  verdict->addStretch(1);
  layout->addLayout(verdict);
  return page;
}

void TrialPanel::set_task_event_source(devices::TaskEventSource* source) {
  source_ = source;
  if (source_) {
    // What queued before the panel listened belongs to no trial of it.
    (void)source_->take_task_events();
    poll_timer_->start();
  } else {
    poll_timer_->stop();
  }
}

void TrialPanel::show_page(Page page) { pages_->setCurrentIndex(page); }

void TrialPanel::poll() {
  if (source_) feed(source_->take_task_events());
}

void TrialPanel::feed(const std::vector<sim::TaskEvent>& events) {
  if (events.empty()) return;
  for (const sim::TaskEvent& event : events) recorder_->on_task_event(event);
  refresh();
}

QString TrialPanel::timer_text() const {
  const double seconds = recorder_->elapsed_s();
  const int minutes = static_cast<int>(seconds / 60.0);
  return QStringLiteral("%1:%2").arg(minutes, 2, 10, QLatin1Char('0')).arg(seconds - 60.0 * minutes, 4, 'f', 1,
                                                                            QLatin1Char('0'));
}

QString TrialPanel::message() const { return message_->text(); }
int TrialPanel::suggestion_count() const { return suggestions_->count(); }

void TrialPanel::refresh() {
  timer_->setText(timer_text());
  switch (recorder_->state()) {
    case st::TrialState::idle:
      state_->setText(tr("Waiting: the first touch of a ring (or Start) starts the timer"));
      break;
    case st::TrialState::running:
      state_->setText(
          tr("Running: %1 of %2 rings placed").arg(recorder_->rings_placed()).arg(settings_.rings_to_place));
      break;
    case st::TrialState::finished:
      state_->setText(tr("Finished: decide the suggestions, then Save"));
      break;
  }
  if (recorder_->state() == st::TrialState::running) {
    tick_timer_->start();
  } else {
    tick_timer_->stop();
  }
  if (const bool running = recorder_->state() == st::TrialState::running; running != was_running_) {
    was_running_ = running;
    emit trialRunningChanged(running, QStringLiteral("%1-%2-%3")
                                          .arg(participant_->currentText(), platform_->currentText(),
                                               kind_->currentText()));
  }
  for (st::ErrorType type : st::kErrorTypes) {
    const int row = static_cast<int>(st::index_of(type));
    tallies_->item(row, 3)->setText(QString::number(recorder_->counts()[st::index_of(type)]));
  }
  weighted_->setText(tr("Weighted error Σ weight × count: %1").arg(recorder_->weighted()));
  const int selected = suggestions_->currentRow();
  suggestions_->clear();
  for (const st::SuggestedError& s : recorder_->pending()) {
    auto* item = new QListWidgetItem(QStringLiteral("%1 s  %2 (%3)  %4")
                                         .arg(s.t_s, 0, 'f', 1)
                                         .arg(text_of(st::label(s.type)))
                                         .arg(st::weight(s.type))
                                         .arg(QString::fromStdString(s.detail)),
                                     suggestions_);
    item->setData(Qt::UserRole, s.id);
  }
  if (suggestions_->count() > 0) suggestions_->setCurrentRow(std::clamp(selected, 0, suggestions_->count() - 1));
}

void TrialPanel::new_trial() {
  // The panel's own monotonic clock: the timer between events and for keys.
  recorder_ = std::make_unique<st::TrialRecorder>(
      settings_, [this] { return static_cast<double>(clock_.nsecsElapsed()) * 1e-9; });
  refresh();
}

void TrialPanel::confirm_selected() {
  if (QListWidgetItem* item = suggestions_->currentItem()) recorder_->confirm(item->data(Qt::UserRole).toInt());
  refresh();
}

void TrialPanel::dismiss_selected() {
  if (QListWidgetItem* item = suggestions_->currentItem()) recorder_->dismiss(item->data(Qt::UserRole).toInt());
  refresh();
}

void TrialPanel::keyPressEvent(QKeyEvent* event) {
  const int key = event->key();
  if (key >= Qt::Key_1 && key <= Qt::Key_6 && pages_->currentIndex() == timed_page) {
    recorder_->tally(st::kErrorTypes[static_cast<std::size_t>(key - Qt::Key_1)]);
  } else if (key == Qt::Key_Backspace) {
    recorder_->undo();
  } else if (key == Qt::Key_F9) {
    recorder_->start();
  } else if (key == Qt::Key_F10) {
    recorder_->stop();
  } else {
    QWidget::keyPressEvent(event);
    return;
  }
  refresh();
}

void TrialPanel::show_message(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? QStringLiteral("QLabel { color: #b00020; font-weight: bold; }") : QString());
}

st::Platform TrialPanel::platform() const {
  const int index = platform_->currentData().toInt();
  return st::kPlatforms[static_cast<std::size_t>(std::clamp(index, 0, 2))];
}

bool TrialPanel::official() const { return kind_->currentData().toBool(); }

}  // namespace lapsurgie::ui::study
