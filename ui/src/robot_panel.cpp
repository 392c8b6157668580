#include "lapsurgie/ui/robot_panel.hpp"

#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QVBoxLayout>

#include "display_format.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "robot_arm_column.hpp"

namespace lapsurgie::ui {

namespace {

constexpr int kFieldPointSize = 12;

void set_point_size(QWidget* widget, int point_size, bool bold) {
  QFont font = widget->font();
  font.setPointSize(point_size);
  font.setBold(bold);
  widget->setFont(font);
}

}  // namespace

bool RobotPanel::confirm_release_dialog(QWidget* parent) {
  QMessageBox box(QMessageBox::Warning, tr("Release the arms to the robot?"),
                  tr("<b>Take the instruments out of the trocars first.</b><br><br>"
                     "Releasing lowers the rt/arm_sdk weight and hands both arms to the G1's own "
                     "controller, which moves them to its own pose. With instruments in the "
                     "trocars that motion is unsafe."),
                  QMessageBox::NoButton, parent);
  box.setObjectName(QStringLiteral("releaseConfirmation"));
  box.setInformativeText(tr("The bridge refuses the release while an arm follows. "
                            "“Take arms over” drives them again from where they are."));
  QPushButton* release = box.addButton(tr("Release arms"), QMessageBox::DestructiveRole);
  QPushButton* cancel = box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(cancel);  // Enter does not release
  box.setEscapeButton(cancel);
  box.exec();
  return box.clickedButton() == release;
}

RobotPanel::RobotPanel(devices::ConsoleControl& control, QWidget* parent)
    : QWidget(parent),
      control_(control),
      confirm_release_(&RobotPanel::confirm_release_dialog),
      phase_(new QLabel(detail::kNoValue, this)),
      request_note_(new QLabel(this)),
      release_(new QPushButton(tr("Release arms to robot…"), this)),
      take_over_(new QPushButton(tr("Take arms over"), this)) {
  setObjectName(QStringLiteral("robotPanel"));
  phase_->setObjectName(QStringLiteral("phaseLabel"));
  set_point_size(phase_, 24, true);
  phase_->setAlignment(Qt::AlignCenter);
  phase_->setMinimumHeight(phase_->fontMetrics().height() * 7 / 5);
  phase_->setWordWrap(true);  // an unknown phase is spelled out

  auto* fields = new QGridLayout;
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);  // fits the right dock's first width (MainWindow)
  layout->addWidget(phase_);
  layout->addLayout(fields);
  int row = 0;
  variant_ = add_field(tr("Robot variant"), QStringLiteral("variantValue"), row++);
  weight_ = add_field(tr("arm_sdk weight"), QStringLiteral("weightValue"), row++);
  lowstate_age_ = add_field(tr("rt/lowstate age"), QStringLiteral("lowstateAgeValue"), row++);
  lowstate_counts_ = add_field(tr("rt/lowstate"), QStringLiteral("lowstateCountsValue"), row++);
  commands_ = add_field(tr("Commands sent"), QStringLiteral("commandsValue"), row++);
  state_age_ = add_field(tr("Bridge state age"), QStringLiteral("stateAgeValue"), row++);
  fields->setColumnStretch(1, 1);

  auto* arms = new QHBoxLayout;
  arms->setSpacing(4);
  for (teleop::Arm arm : teleop::kArms) {
    auto* column = new detail::RobotArmColumn(arm, this);
    columns_[teleop::index_of(arm)] = column;
    arms->addWidget(column, 1);
  }
  layout->addLayout(arms);

  release_->setObjectName(QStringLiteral("releaseArmsButton"));
  release_->setToolTip(tr("Hands the arms to the G1's own controller, which moves them: only with the "
                          "instruments out of the trocars. Available while the bridge is active."));
  take_over_->setObjectName(QStringLiteral("takeOverArmsButton"));
  take_over_->setToolTip(tr("The bridge takes the arms over where they are (no motion). "
                            "Available once they are released."));
  auto* buttons = new QHBoxLayout;
  for (QPushButton* button : {release_, take_over_}) {
    set_point_size(button, kFieldPointSize, true);
    button->setMinimumHeight(button->fontMetrics().height() * 5 / 2);
    button->setEnabled(false);
    buttons->addWidget(button);
  }
  layout->addLayout(buttons);
  request_note_->setObjectName(QStringLiteral("requestNote"));
  request_note_->setWordWrap(true);
  set_point_size(request_note_, kFieldPointSize, false);
  layout->addWidget(request_note_);
  layout->addStretch(1);

  connect(release_, &QPushButton::clicked, this, &RobotPanel::request_release);
  connect(take_over_, &QPushButton::clicked, this, &RobotPanel::request_take_over);
  refresh(std::nullopt);
}

QLabel* RobotPanel::add_field(const QString& caption, const QString& object_name, int row) {
  auto* grid = static_cast<QGridLayout*>(layout()->itemAt(1)->layout());
  auto* name = new QLabel(caption, this);
  set_point_size(name, kFieldPointSize, false);
  auto* value = new QLabel(detail::kNoValue, this);
  value->setObjectName(object_name);
  value->setTextInteractionFlags(Qt::TextSelectableByMouse);
  value->setWordWrap(true);
  set_point_size(value, kFieldPointSize, true);
  grid->addWidget(name, row, 0);
  grid->addWidget(value, row, 1);
  return value;
}

QString RobotPanel::fieldText(const QString& object_name) const {
  const auto* label = findChild<QLabel*>(object_name);
  return label ? label->text() : QString();
}

QWidget* RobotPanel::column(teleop::Arm arm) const { return columns_[teleop::index_of(arm)]; }

void RobotPanel::showTelemetry(const TelemetryBatch& batch) {
  refresh(batch.latest ? std::optional<double>(batch.latest->t) : std::nullopt);
}

void RobotPanel::refresh(std::optional<double> now) {
  now_ = now;
  const std::string phase_before = display_.bridge.phase;
  const Tone tone_before = display_.bridge.phase_tone;
  display_ = robot_display(control_.bridge_state(), now, locale());
  const BridgeHeaderDisplay& bridge = display_.bridge;
  phase_->setText(bridge.phase_text);
  // Style sheets are re-polished on every set: only when the tone changes.
  if (!shown_once_ || bridge.phase_tone != tone_before) {
    phase_->setStyleSheet(QStringLiteral("QLabel { background: %1; color: %2; padding: 4px; }")
                              .arg(tone_background(bridge.phase_tone).name(),
                                   tone_foreground(bridge.phase_tone).name()));
  }
  variant_->setText(bridge.variant_text);
  weight_->setText(bridge.weight_text);
  lowstate_age_->setText(bridge.lowstate_age_text);
  lowstate_counts_->setText(bridge.lowstate_counts_text);
  commands_->setText(bridge.commands_text);
  state_age_->setText(bridge.state_age_text);
  for (std::size_t i = 0; i < columns_.size(); ++i) columns_[i]->show_arm(display_.arms[i]);
  release_->setEnabled(bridge.can_release);
  take_over_->setEnabled(bridge.can_take_over);
  // A note about a request is about the phase it was made in.
  if (shown_once_ && bridge.phase != phase_before) request_note_->clear();
  shown_once_ = true;
  emit displayChanged();
  if (bridge.present && !appeared_) {
    appeared_ = true;
    emit bridgeAppeared();
  }
}

void RobotPanel::request_release() {
  if (!display_.bridge.can_release) return;
  if (!confirm_release_ || !confirm_release_(this)) {
    request_note_->setText(tr("Release cancelled: the arms stay driven by the console."));
    return;
  }
  // The dialog may have been open a while: the release goes out only if
  // the bridge is still active and reporting.
  refresh(now_);
  if (!display_.bridge.can_release) {
    request_note_->setText(
        tr("Release not sent: the bridge is no longer active (%1).").arg(display_.bridge.phase_text));
    return;
  }
  control_.request_bridge("release");
  request_note_->setText(tr("Release requested: the bridge lowers the weight unless an arm follows."));
}

void RobotPanel::request_take_over() {
  if (!display_.bridge.can_take_over) return;
  control_.request_bridge("takeover");
  request_note_->setText(tr("Take-over requested: the bridge holds the measured q while the weight ramps up."));
}

}  // namespace lapsurgie::ui
