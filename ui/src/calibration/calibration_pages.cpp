#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>
#include <utility>

#include "lapsurgie/ui/calibration/calibration_pages.hpp"

namespace lapsurgie::ui::calibration {

namespace {

QLabel* wrapped_label(const QString& name, QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setObjectName(name);
  label->setWordWrap(true);
  label->setTextFormat(Qt::PlainText);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

}  // namespace

PrerequisitesPage::PrerequisitesPage(const QString& intro, QWidget* parent) : QWizardPage(parent) {
  setObjectName(QStringLiteral("prerequisitesPage"));
  setTitle(tr("What you need"));
  auto* intro_label = new QLabel(intro, this);
  intro_label->setWordWrap(true);
  controls_ = new QFormLayout;
  list_ = wrapped_label(QStringLiteral("prerequisitesList"), this);
  problem_ = wrapped_label(QStringLiteral("prerequisitesProblem"), this);
  problem_->setStyleSheet(QStringLiteral("color: #c62828; font-weight: bold;"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(intro_label);
  layout->addLayout(controls_);
  layout->addWidget(list_);
  layout->addWidget(problem_);
  layout->addStretch();
}

void PrerequisitesPage::addControl(const QString& label, QWidget* control) { controls_->addRow(label, control); }

void PrerequisitesPage::setPrerequisites(std::vector<Prerequisite> prerequisites) {
  const bool was_complete = isComplete();
  prerequisites_ = std::move(prerequisites);
  QStringList lines;
  QString first_problem;
  for (const Prerequisite& item : prerequisites_) {
    if (item.problem.isEmpty()) {
      lines << tr("✔ %1").arg(item.what);
    } else {
      lines << tr("✘ %1 — %2").arg(item.what, item.problem);
      if (first_problem.isEmpty()) first_problem = tr("Missing: %1 — %2").arg(item.what, item.problem);
    }
  }
  list_->setText(lines.join(QLatin1Char('\n')));
  problem_->setText(first_problem);
  problem_->setVisible(!first_problem.isEmpty());
  if (was_complete != isComplete()) emit completeChanged();
}

bool PrerequisitesPage::isComplete() const {
  if (prerequisites_.empty()) return false;
  for (const Prerequisite& item : prerequisites_) {
    if (!item.problem.isEmpty()) return false;
  }
  return true;
}

QString PrerequisitesPage::listText() const { return list_->text(); }
QString PrerequisitesPage::problemText() const { return problem_->text(); }

ReviewPage::ReviewPage(const QString& intro, QWidget* parent) : QWizardPage(parent) {
  setObjectName(QStringLiteral("reviewPage"));
  setTitle(tr("Review"));
  setSubTitle(intro);
  auto* numbers = new QWidget(this);
  numbers->setObjectName(QStringLiteral("reviewNumbers"));
  numbers_ = new QFormLayout(numbers);
  view_ = new CalibrationImageView(this);
  view_->setObjectName(QStringLiteral("reviewView"));
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(numbers, 0);
  layout->addWidget(view_, 1);
}

void ReviewPage::setRows(const std::vector<ReviewRow>& rows) {
  while (numbers_->rowCount() > 0) numbers_->removeRow(0);
  for (const ReviewRow& row : rows) {
    auto* value = wrapped_label(QStringLiteral("review_%1").arg(row.key), numbers_->parentWidget());
    value->setText(row.value);
    numbers_->addRow(row.label, value);
  }
}

QString ReviewPage::value(const QString& key) const {
  const auto* label = numbers_->parentWidget()->findChild<QLabel*>(QStringLiteral("review_%1").arg(key));
  return label != nullptr ? label->text() : QString();
}

SavePage::SavePage(QWidget* parent) : QWizardPage(parent) {
  setObjectName(QStringLiteral("savePage"));
  setTitle(tr("Save"));
  setSubTitle(tr("Write the calibration file; the console uses it from then on."));
  setFinalPage(true);
  path_ = wrapped_label(QStringLiteral("savePath"), this);
  save_button_ = new QPushButton(tr("&Save"), this);
  save_button_->setObjectName(QStringLiteral("saveButton"));
  status_ = wrapped_label(QStringLiteral("saveStatus"), this);
  connect(save_button_, &QPushButton::clicked, this, &SavePage::save);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(path_);
  layout->addWidget(save_button_, 0, Qt::AlignLeft);
  layout->addWidget(status_);
  layout->addStretch();
}

void SavePage::prepare(const std::filesystem::path& file, Save save) {
  save_ = std::move(save);
  saved_ = false;
  path_->setText(tr("File: %1").arg(QString::fromStdString(file.string())));
  status_->clear();
  status_->setStyleSheet({});
  emit completeChanged();
}

void SavePage::save() {
  if (!save_) return;
  const Expected<std::filesystem::path> written = save_();
  if (!written) {
    status_->setStyleSheet(QStringLiteral("color: #c62828; font-weight: bold;"));
    status_->setText(tr("Not saved: %1").arg(QString::fromStdString(written.error().message)));
    return;
  }
  const QString path = QString::fromStdString(written.value().string());
  status_->setStyleSheet(QStringLiteral("color: #2e7d32; font-weight: bold;"));
  status_->setText(tr("Saved to %1").arg(path));
  saved_ = true;
  emit completeChanged();
  emit saved(path);
}

QString SavePage::statusText() const { return status_->text(); }

}  // namespace lapsurgie::ui::calibration
