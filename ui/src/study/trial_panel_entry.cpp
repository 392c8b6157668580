// The trial panel's by-hand page, its choice of the next trial and Save.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTabWidget>

#include "lapsurgie/ui/study/study_session.hpp"
#include "lapsurgie/ui/study/trial_panel.hpp"

namespace lapsurgie::ui::study {

QWidget* TrialPanel::build_manual_page() {
  auto* page = new QWidget(this);
  auto* form = new QFormLayout(page);
  manual_time_ = new QDoubleSpinBox(page);
  manual_time_->setObjectName(QStringLiteral("studyManualTime"));
  manual_time_->setRange(0.0, 24 * 3600.0);
  manual_time_->setDecimals(2);
  manual_time_->setSuffix(QStringLiteral(" s"));
  form->addRow(tr("Time (first touch → last ring placed)"), manual_time_);
  manual_weighted_ = new QLabel(page);
  manual_weighted_->setObjectName(QStringLiteral("studyManualWeighted"));
  auto update_weighted = [this] {
    st::ErrorCounts counts{};
    for (std::size_t i = 0; i < counts.size(); ++i) counts[i] = manual_counts_[i]->value();
    manual_weighted_->setText(QString::number(st::weighted_error(counts)));
  };
  for (st::ErrorType type : st::kErrorTypes) {
    auto* count = new QSpinBox(page);
    count->setObjectName(QStringLiteral("studyManualCount%1").arg(st::index_of(type)));
    count->setRange(0, 999);
    connect(count, &QSpinBox::valueChanged, this, update_weighted);
    manual_counts_[st::index_of(type)] = count;
    const std::string_view label = st::label(type);
    form->addRow(tr("%1 (weight %2)")
                     .arg(QString::fromUtf8(label.data(), static_cast<qsizetype>(label.size())))
                     .arg(st::weight(type)),
                 count);
  }
  form->addRow(tr("Weighted error"), manual_weighted_);
  update_weighted();
  return page;
}

void TrialPanel::reload() {
  const QString current = participant_->currentText();
  {
    const QSignalBlocker block(participant_);
    participant_->clear();
    if (auto stored = session_.load()) {
      for (const st::Participant& p : stored->participants) {
        participant_->addItem(QString::fromStdString(p.code));
      }
    }
    const int again = participant_->findText(current);
    if (again >= 0) participant_->setCurrentIndex(again);
  }
  // A trial in progress keeps what the observer chose for it.
  if (recorder_->state() == st::TrialState::idle || participant_->currentText() != current) suggest_next();
}

void TrialPanel::suggest_next() {
  const std::string code = participant_->currentText().toStdString();
  const QSignalBlocker block_platform(platform_);
  const QSignalBlocker block_kind(kind_);
  platform_->clear();
  auto order = session_.platform_order(code);
  for (st::Platform p : order ? order.value() : st::kPlatforms) {
    platform_->addItem(platform_name(p), static_cast<int>(st::index_of(p)));
  }
  auto next = session_.next_trial(code);
  if (!next) return;
  platform_->setCurrentIndex(platform_->findData(static_cast<int>(st::index_of(next->platform))));
  kind_->setCurrentIndex(kind_->findData(next->official));
  number_->setValue(next->number);
  show_page(next->platform == st::Platform::humanoid ? timed_page : manual_page);
}

void TrialPanel::save() {
  const std::string code = participant_->currentText().toStdString();
  // Decided now: saving reloads the choice, which may switch the page.
  const bool timed = pages_->currentIndex() == timed_page;
  Expected<st::Trial> trial = Error{""};
  if (timed) {
    trial = recorder_->trial(code, platform(), number_->value(), official());
  } else {
    st::ErrorCounts counts{};
    for (std::size_t i = 0; i < counts.size(); ++i) counts[i] = manual_counts_[i]->value();
    trial = st::manual_trial(code, platform(), number_->value(), official(), manual_time_->value(), counts);
  }
  if (!trial) {
    show_message(QString::fromStdString(trial.error().message), true);
    return;
  }
  if (auto recorded = session_.record_trial(trial.value()); !recorded) {
    show_message(tr("Not saved: %1").arg(QString::fromStdString(recorded.error().message)), true);
    return;
  }
  show_message(tr("Saved %1 %2 %3 trial %4: %5 s, weighted error %6")
                   .arg(QString::fromStdString(code), platform_name(trial->platform),
                        trial->official ? tr("official") : tr("training"))
                   .arg(trial->number)
                   .arg(trial->time_s, 0, 'f', 1)
                   .arg(st::weighted_error(trial->errors)),
               false);
  const st::Trial stored = trial.value();
  if (timed) {
    new_trial();
  } else {
    manual_time_->setValue(0.0);
    for (QSpinBox* count : manual_counts_) count->setValue(0);
  }
  emit saved(stored);
}

}  // namespace lapsurgie::ui::study
