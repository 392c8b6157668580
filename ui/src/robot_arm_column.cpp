// One G1 arm's column: large text, colour always paired with a word.
#include "robot_arm_column.hpp"

#include <QFontMetrics>
#include <QGridLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <utility>

#include "display_format.hpp"
#include "joint_bar.hpp"

namespace lapsurgie::ui::detail {

namespace {

QLabel* text_label(QWidget* parent, int point_size, bool bold = false) {
  auto* label = new QLabel(kNoValue, parent);
  QFont font = label->font();
  font.setPointSize(point_size);
  font.setBold(bold);
  label->setFont(font);
  return label;
}

// A silent bridge's last words: readable, visibly not current.
const QString kStaleStyle = QStringLiteral("QLabel { color: #707070; }");

QString band_style(Tone tone) {
  return QStringLiteral("QLabel { background: %1; color: %2; padding: 4px; }")
      .arg(tone_background(tone).name(), tone_foreground(tone).name());
}

}  // namespace

RobotArmColumn::RobotArmColumn(teleop::Arm arm, QWidget* parent)
    : QFrame(parent),
      mode_(text_label(this, 18, true)),
      cause_(text_label(this, 14, true)),
      message_(text_label(this, 12)),
      ik_(text_label(this, 13)) {
  const QString side = arm == teleop::Arm::left ? QStringLiteral("left") : QStringLiteral("right");
  setObjectName(side + QStringLiteral("RobotArmColumn"));
  setFrameShape(QFrame::StyledPanel);
  mode_->setObjectName(side + QStringLiteral("ModeLabel"));
  mode_->setAlignment(Qt::AlignCenter);
  mode_->setMinimumHeight(mode_->fontMetrics().height() * 7 / 5);
  mode_->setWordWrap(true);  // an unknown mode is spelled out
  cause_->setObjectName(side + QStringLiteral("CauseLabel"));
  cause_->setWordWrap(true);
  cause_->setMinimumHeight(cause_->fontMetrics().height());
  message_->setObjectName(side + QStringLiteral("MessageLabel"));
  message_->setWordWrap(true);
  // Two lines each, so both columns' bars line up for the usual messages.
  message_->setMinimumHeight(2 * message_->fontMetrics().lineSpacing());
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  ik_->setObjectName(side + QStringLiteral("IkValue"));
  ik_->setWordWrap(true);
  message_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  ik_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  ik_->setMinimumHeight(2 * ik_->fontMetrics().lineSpacing());

  auto* title = text_label(this, 16, true);
  title->setText(arm == teleop::Arm::left ? tr("Left arm") : tr("Right arm"));
  title->setAlignment(Qt::AlignCenter);

  auto* ik_row = new QHBoxLayout;
  QLabel* ik_caption = text_label(this, 13);
  ik_caption->setText(tr("IK"));
  ik_row->addWidget(ik_caption, 0, Qt::AlignTop);
  ik_row->addWidget(ik_, 1);

  auto* grid = new QGridLayout;
  grid->setVerticalSpacing(2);
  grid->setHorizontalSpacing(4);
  for (std::size_t i = 0; i < kJoints; ++i) {
    JointRow& row = joints_[i];
    const QString index = QString::number(i);
    row.name = text_label(this, 11);
    row.name->setObjectName(side + QStringLiteral("JointName") + index);
    row.name->setText(QString::fromLatin1(kG1ArmJointShortNames[i]));
    row.value = text_label(this, 13, true);
    row.value->setObjectName(side + QStringLiteral("JointValue") + index);
    row.value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    // As wide as the widest angle: the column keeps its width as the values change.
    row.value->setMinimumWidth(QFontMetrics(row.value->font()).horizontalAdvance(QStringLiteral("-000.0°")));
    row.bar = new JointBar(this);
    row.bar->setObjectName(side + QStringLiteral("JointBar") + index);
    const int top = 2 * static_cast<int>(i);
    grid->addWidget(row.name, top, 0);
    grid->addWidget(row.value, top, 1);
    grid->addWidget(row.bar, top + 1, 0, 1, 2);  // the bar says its level in words
  }
  grid->setColumnStretch(0, 1);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);  // both columns fit the right dock's first width
  layout->addWidget(title);
  layout->addWidget(mode_);
  layout->addWidget(cause_);
  layout->addWidget(message_);
  layout->addLayout(ik_row);
  layout->addSpacing(6);
  layout->addLayout(grid);
  layout->addStretch(1);
}

void RobotArmColumn::show_joint(JointRow& row, const JointDisplay* joint, bool stale) {
  JointDisplay none;
  none.value_text = kNoValue;
  const JointDisplay& shown = joint ? *joint : none;
  if (joint) row.name->setText(joint->name);
  row.value->setText(shown.value_text);
  // Style sheets are re-polished on every set: only when staleness changes.
  if (!shown_once_ || display_.stale != stale) row.value->setStyleSheet(stale ? kStaleStyle : QString());
  row.bar->show_joint(shown, stale);
}

void RobotArmColumn::show_arm(const BridgeArmDisplay& display) {
  mode_->setText(display.mode_text);
  if (!shown_once_ || display.mode_tone != display_.mode_tone) mode_->setStyleSheet(band_style(display.mode_tone));
  // Empty lines stay in place: the bars do not jump when the mode changes.
  cause_->setText(display.cause_text);
  message_->setText(display.message);
  ik_->setText(display.ik_text);
  if (!shown_once_ || display.stale != display_.stale) {
    for (QLabel* label : {message_, ik_}) label->setStyleSheet(display.stale ? kStaleStyle : QString());
  }
  for (std::size_t i = 0; i < kJoints; ++i) {
    const JointDisplay* joint = i < display.joints.size() ? &display.joints[i] : nullptr;
    show_joint(joints_[i], joint, display.stale);
  }
  display_ = display;
  shown_once_ = true;
}

}  // namespace lapsurgie::ui::detail
