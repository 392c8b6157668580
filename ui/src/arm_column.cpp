// One arm's column: large text, colour always paired with a word.
#include <QGridLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <utility>

#include "lapsurgie/ui/arms_panel.hpp"

namespace lapsurgie::ui {

namespace {

QLabel* value_label(QWidget* parent, int point_size, bool bold = false) {
  auto* label = new QLabel(QStringLiteral("—"), parent);
  QFont font = label->font();
  font.setPointSize(point_size);
  font.setBold(bold);
  label->setFont(font);
  return label;
}

QString level_style(ThetaLevel level) {
  switch (level) {
    case ThetaLevel::normal: return QString();
    case ThetaLevel::warning:
      return QStringLiteral("QLabel { background: #f0b000; color: black; padding: 2px 6px; }");
    case ThetaLevel::limit:
      return QStringLiteral("QLabel { background: #c01c28; color: white; padding: 2px 6px; }");
  }
  return QString();
}

}  // namespace

ArmColumn::ArmColumn(teleop::Arm arm, QWidget* parent)
    : QFrame(parent),
      arm_(arm),
      state_label_(value_label(this, 26, true)),
      theta1_value_(value_label(this, 18, true)),
      theta1_level_(value_label(this, 14, true)),
      theta2_value_(value_label(this, 18, true)),
      theta2_level_(value_label(this, 14, true)),
      insertion_(value_label(this, 16)),
      inverse_(value_label(this, 16)),
      tracking_(value_label(this, 16)),
      jaw_(value_label(this, 16)),
      orientation_(value_label(this, 16)) {
  const QString side = arm == teleop::Arm::left ? QStringLiteral("left") : QStringLiteral("right");
  setObjectName(side + QStringLiteral("ArmColumn"));
  setFrameShape(QFrame::StyledPanel);
  state_label_->setObjectName(QStringLiteral("stateLabel"));
  state_label_->setAlignment(Qt::AlignCenter);
  state_label_->setMinimumHeight(56);
  theta1_value_->setObjectName(QStringLiteral("theta1Value"));
  theta1_level_->setObjectName(QStringLiteral("theta1Level"));
  theta2_value_->setObjectName(QStringLiteral("theta2Value"));
  theta2_level_->setObjectName(QStringLiteral("theta2Level"));
  insertion_->setObjectName(QStringLiteral("insertionValue"));
  inverse_->setObjectName(QStringLiteral("inverseValue"));
  tracking_->setObjectName(QStringLiteral("trackingValue"));
  jaw_->setObjectName(QStringLiteral("jawValue"));
  orientation_->setObjectName(QStringLiteral("orientationValue"));

  auto* title = value_label(this, 16, true);
  title->setText(arm == teleop::Arm::left ? tr("Left arm") : tr("Right arm"));
  title->setAlignment(Qt::AlignCenter);

  auto* grid = new QGridLayout;
  int row = 0;
  const auto add_row = [&](const QString& name, QLabel* value, QLabel* level = nullptr) {
    QLabel* caption = value_label(this, 14);
    caption->setText(name);
    grid->addWidget(caption, row, 0);
    grid->addWidget(value, row, 1);
    if (level) grid->addWidget(level, row, 2);
    ++row;
  };
  add_row(tr("θ1"), theta1_value_, theta1_level_);
  add_row(tr("θ2"), theta2_value_, theta2_level_);
  add_row(tr("Insertion"), insertion_);
  add_row(tr("Inverse"), inverse_);
  add_row(tr("Tracking error"), tracking_);
  add_row(tr("Jaw"), jaw_);
  add_row(tr("Orientation"), orientation_);
  grid->setColumnStretch(1, 1);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(title);
  layout->addWidget(state_label_);
  layout->addLayout(grid);
  layout->addStretch(1);
}

QString ArmColumn::thetaLevelName() const {
  switch (display_.theta_level) {
    case ThetaLevel::normal: return QStringLiteral("normal");
    case ThetaLevel::warning: return QStringLiteral("warning");
    case ThetaLevel::limit: return QStringLiteral("limit");
  }
  return QStringLiteral("limit");
}

QString ArmColumn::thetaText(int which) const {
  const QLabel* value = which == 1 ? theta1_value_ : theta2_value_;
  const QLabel* level = which == 1 ? theta1_level_ : theta2_level_;
  return value->text() + QLatin1Char(' ') + level->text();
}

void ArmColumn::show_theta(QLabel* value, QLabel* level, const ThetaDisplay& theta,
                           const ThetaDisplay& before) {
  value->setText(theta.value_text);
  level->setText(theta.level_text);
  // Style sheets are re-polished on every set: only when the level changes.
  if (!shown_once_ || theta.level != before.level) level->setStyleSheet(level_style(theta.level));
}

void ArmColumn::showDisplay(const ArmDisplay& display) {
  const ArmDisplay before = std::exchange(display_, display);
  state_label_->setText(display.state_text);
  if (!shown_once_ || display.state != before.state) {
    state_label_->setStyleSheet(QStringLiteral("QLabel { background: %1; color: %2; padding: 4px; }")
                                    .arg(display.state_background.name(), display.state_foreground.name()));
  }
  show_theta(theta1_value_, theta1_level_, display.theta1, before.theta1);
  show_theta(theta2_value_, theta2_level_, display.theta2, before.theta2);
  insertion_->setText(display.insertion_text);
  inverse_->setText(display.inverse_text);
  tracking_->setText(display.tracking_text);
  jaw_->setText(display.jaw_text);
  orientation_->setText(display.orientation_text);
  shown_once_ = true;
  emit displayChanged();
}

}  // namespace lapsurgie::ui
