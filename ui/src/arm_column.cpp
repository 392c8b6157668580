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
      theta1_value_(value_label(this, 17, true)),
      theta1_level_(value_label(this, 13, true)),
      theta2_value_(value_label(this, 17, true)),
      theta2_level_(value_label(this, 13, true)),
      insertion_(value_label(this, 15)),
      inverse_(value_label(this, 15)),
      tracking_(value_label(this, 15)),
      jaw_(value_label(this, 15)),
      orientation_(value_label(this, 15)) {
  const QString side = arm == teleop::Arm::left ? QStringLiteral("left") : QStringLiteral("right");
  setObjectName(side + QStringLiteral("ArmColumn"));
  setFrameShape(QFrame::StyledPanel);
  state_label_->setObjectName(QStringLiteral("stateLabel"));
  state_label_->setAlignment(Qt::AlignCenter);
  // The state word with room around it, at any DPI (the font is in points).
  state_label_->setMinimumHeight(state_label_->fontMetrics().height() * 7 / 5);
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

  // θ1 and θ2 each on a row of their own with their level; the other
  // figures two to a row, so that the column fits a 768-px-high screen.
  auto* grid = new QGridLayout;
  const auto add_cell = [&](const QString& name, QLabel* value, int row, int column) {
    QLabel* caption = value_label(this, 13);
    caption->setText(name);
    grid->addWidget(caption, row, column);
    grid->addWidget(value, row, column + 1);
  };
  add_cell(tr("θ1"), theta1_value_, 0, 0);
  grid->addWidget(theta1_level_, 0, 2, 1, 2, Qt::AlignLeft);
  add_cell(tr("θ2"), theta2_value_, 1, 0);
  grid->addWidget(theta2_level_, 1, 2, 1, 2, Qt::AlignLeft);
  add_cell(tr("Insertion"), insertion_, 2, 0);
  add_cell(tr("Jaw"), jaw_, 2, 2);
  add_cell(tr("Tracking"), tracking_, 3, 0);
  add_cell(tr("Inverse"), inverse_, 3, 2);
  add_cell(tr("Orientation"), orientation_, 4, 0);
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(3, 1);

  auto* layout = new QVBoxLayout(this);
  layout->setSpacing(2);
  grid->setVerticalSpacing(2);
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
