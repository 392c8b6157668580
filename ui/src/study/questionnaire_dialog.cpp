#include "lapsurgie/ui/study/questionnaire_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "lapsurgie/ui/study/study_session.hpp"

namespace lapsurgie::ui::study {

QuestionnaireDialog::QuestionnaireDialog(StudySession& session, QWidget* parent)
    : QDialog(parent), session_(session) {
  setObjectName(QStringLiteral("studyQuestionnaireDialog"));
  setWindowTitle(tr("Questionnaire"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  participant_ = new QComboBox(this);
  participant_->setObjectName(QStringLiteral("questionnaireParticipant"));
  if (auto stored = session_.load()) {
    for (const st::Participant& p : stored->participants) participant_->addItem(QString::fromStdString(p.code));
  }
  platform_ = new QComboBox(this);
  platform_->setObjectName(QStringLiteral("questionnairePlatform"));
  for (st::Platform p : st::kPlatforms) platform_->addItem(platform_name(p), static_cast<int>(st::index_of(p)));
  form->addRow(tr("Participant"), participant_);
  form->addRow(tr("Platform"), platform_);
  for (st::TlxItem item : st::kTlxItems) {
    auto* score = new QSpinBox(this);
    score->setObjectName(QStringLiteral("questionnaire_%1").arg(QString::fromUtf8(st::key(item).data())));
    score->setRange(1, 10);
    score->setValue(5);
    scores_[st::index_of(item)] = score;
    const std::string_view label = st::label(item);
    form->addRow(tr("%1 (1–10)").arg(QString::fromUtf8(label.data(), static_cast<qsizetype>(label.size()))), score);
  }
  layout->addLayout(form);
  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("questionnaireMessage"));
  message_->setWordWrap(true);
  layout->addWidget(message_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Save)->setObjectName(QStringLiteral("questionnaireSave"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QuestionnaireDialog::save);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
}

void QuestionnaireDialog::preset(const QString& participant, st::Platform platform) {
  if (const int at = participant_->findText(participant); at >= 0) participant_->setCurrentIndex(at);
  platform_->setCurrentIndex(platform_->findData(static_cast<int>(st::index_of(platform))));
}

QString QuestionnaireDialog::message() const { return message_->text(); }

void QuestionnaireDialog::save() {
  st::Questionnaire questionnaire;
  questionnaire.participant = participant_->currentText().toStdString();
  questionnaire.platform = st::kPlatforms[static_cast<std::size_t>(platform_->currentData().toInt())];
  for (std::size_t i = 0; i < scores_.size(); ++i) questionnaire.scores[i] = scores_[i]->value();
  if (questionnaire.participant.empty()) {
    message_->setText(tr("Not saved: choose a participant (Study ▸ New participant… adds one)"));
    return;
  }
  if (auto saved = session_.record_questionnaire(questionnaire); !saved) {
    message_->setText(tr("Not saved: %1").arg(QString::fromStdString(saved.error().message)));
    return;
  }
  accept();
}

}  // namespace lapsurgie::ui::study
