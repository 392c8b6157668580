#include "lapsurgie/ui/instrument_panel.hpp"

#include <QFileDialog>
#include <QGridLayout>
#include <QMessageBox>

#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/inverse_result_view.hpp"
#include "lapsurgie/ui/profile_summary_view.hpp"
#include "lapsurgie/ui/tip_target_editor.hpp"

namespace lapsurgie::ui {

InstrumentPanel::InstrumentPanel(InstrumentPanelController& controller, QWidget* parent)
    : QWidget(parent),
      controller_(controller),
      profile_view_(new ProfileSummaryView(this)),
      target_editor_(new TipTargetEditor(this)),
      result_view_(new InverseResultView(this)) {
  setObjectName(QStringLiteral("instrumentPanel"));

  // Profile and input on the left, the answer on the right: the eye goes from
  // what was typed to what came out.
  auto* layout = new QGridLayout(this);
  layout->addWidget(profile_view_, 0, 0);
  layout->addWidget(target_editor_, 1, 0);
  layout->addWidget(result_view_, 0, 1, 2, 1);
  layout->setColumnStretch(0, 1);
  layout->setColumnStretch(1, 1);
  layout->setRowStretch(2, 1);

  connect(target_editor_, &TipTargetEditor::target_entered, &controller_,
          &InstrumentPanelController::set_target);
  connect(&controller_, &InstrumentPanelController::target_changed, target_editor_,
          &TipTargetEditor::set_target);
  connect(&controller_, &InstrumentPanelController::result_changed, result_view_,
          &InverseResultView::show_result);
  connect(&controller_, &InstrumentPanelController::profile_changed, this,
          &InstrumentPanel::show_profile);

  show_profile();
  target_editor_->set_target(controller_.target());
  result_view_->show_result(controller_.result());
}

bool InstrumentPanel::load_profile_file(const QString& path) {
  const std::optional<QString> error = controller_.load_profile_file(path);
  if (error) {
    show_error(*error);
    return false;
  }
  last_error_text_.clear();
  return true;
}

void InstrumentPanel::choose_profile_file() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open instrument profile"), QString(), tr("Instrument profiles (*.json);;All files (*)"));
  if (!path.isEmpty()) load_profile_file(path);
}

void InstrumentPanel::show_profile() {
  profile_view_->show_profile(controller_.profile_display());
  emit status_message(tr("Instrument profile '%1' loaded")
                          .arg(QString::fromStdString(controller_.profile().name)));
}

void InstrumentPanel::show_error(const QString& message) {
  last_error_text_ = message;
  if (!error_box_) {
    error_box_ = new QMessageBox(QMessageBox::Warning, tr("Instrument profile not loaded"),
                                 QString(), QMessageBox::Ok, this);
    error_box_->setObjectName(QStringLiteral("profileErrorBox"));
    error_box_->setAttribute(Qt::WA_DeleteOnClose);
  }
  error_box_->setText(tr("The instrument profile was not loaded. The profile '%1' stays in use.")
                          .arg(QString::fromStdString(controller_.profile().name)));
  error_box_->setInformativeText(message);
  error_box_->open();
  emit status_message(tr("Instrument profile not loaded: %1").arg(message));
}

}  // namespace lapsurgie::ui
