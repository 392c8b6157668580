#include "lapsurgie/ui/master_pad.hpp"

#include <QButtonGroup>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <QtMath>
#include <algorithm>
#include <cmath>

#include "display_format.hpp"
#include "master_pad_canvas.hpp"

namespace lapsurgie::ui {
namespace {

using teleop::Arm;

constexpr double kMmPerM = 1000.0;

QString arm_name(Arm arm) { return arm == Arm::left ? MasterPad::tr("Left") : MasterPad::tr("Right"); }

}  // namespace

MasterPad::MasterPad(std::shared_ptr<devices::InteractiveHands> hands, const teleop::TeleopConfig& config,
                     QWidget* parent)
    : QWidget(parent),
      hands_(std::move(hands)),
      view_R_master_(config.view_R_master),
      start_master_T_m_{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()},
      canvas_(new detail::MasterPadCanvas(this)),
      gripper_slider_(new QSlider(Qt::Horizontal, this)),
      gripper_label_(new QLabel(this)),
      edge_message_(new QLabel(this)) {
  setObjectName(QStringLiteral("masterPad"));
  setFocusPolicy(Qt::StrongFocus);
  if (hands_) {
    for (Arm arm : teleop::kArms) start_master_T_m_[teleop::index_of(arm)] = hands_->pose(arm);
  }

  auto* arm_group = new QButtonGroup(this);
  auto* arm_row = new QHBoxLayout;
  arm_row->addWidget(new QLabel(tr("Arm:"), this));
  for (Arm arm : teleop::kArms) {
    auto* button = new QPushButton(tr("%1 (%2)").arg(arm_name(arm)).arg(teleop::index_of(arm) + 1), this);
    button->setObjectName(arm == Arm::left ? QStringLiteral("leftArmButton") : QStringLiteral("rightArmButton"));
    button->setCheckable(true);
    // The pad keeps the keyboard focus for 1 / 2 / O / C.
    button->setFocusPolicy(Qt::NoFocus);
    arm_group->addButton(button);
    arm_row->addWidget(button);
    connect(button, &QPushButton::clicked, this, [this, arm] { selectArm(arm); });
    arm_buttons_[teleop::index_of(arm)] = button;
  }
  arm_row->addStretch(1);
  auto* gain_label = new QLabel(
      tr("Gain: %1 mm of hand per pixel = %2 mm of tip (scale %3); range ±%4 mm")
          .arg(detail::fixed(locale(), kGainMPerPixel * kMmPerM, 1),
               detail::fixed(locale(), kGainMPerPixel * config.scale * kMmPerM, 2),
               detail::fixed(locale(), config.scale, 2), detail::fixed(locale(), kRangeM * kMmPerM, 0)),
      this);
  gain_label->setObjectName(QStringLiteral("gainLabel"));
  arm_row->addWidget(gain_label);

  gripper_slider_->setObjectName(QStringLiteral("gripperSlider"));
  gripper_slider_->setRange(0, static_cast<int>(kGripperMaxDeg));
  gripper_slider_->setFocusPolicy(Qt::NoFocus);
  gripper_label_->setObjectName(QStringLiteral("gripperLabel"));
  gripper_label_->setMinimumWidth(gripper_label_->fontMetrics().horizontalAdvance(tr("Gripper 60° (O open, C close)")));
  connect(gripper_slider_, &QSlider::valueChanged, this,
          [this](int degrees) { setGripper(qDegreesToRadians(static_cast<double>(degrees))); });
  auto* gripper_row = new QHBoxLayout;
  gripper_row->addWidget(gripper_label_);
  gripper_row->addWidget(gripper_slider_, 1);

  edge_message_->setObjectName(QStringLiteral("edgeMessage"));
  edge_message_->setStyleSheet(QStringLiteral("color: red; font-weight: bold;"));
  edge_message_->setWordWrap(true);

  auto* help = new QLabel(tr("Left drag: move right/down as in the image · wheel or right drag: forward/back · "
                             "keys 1 / 2: arm · O / C: open / close the gripper"),
                          this);
  help->setWordWrap(true);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(arm_row);
  layout->addWidget(canvas_, 1);
  layout->addLayout(gripper_row);
  layout->addWidget(edge_message_);
  layout->addWidget(help);

  connect(canvas_, &detail::MasterPadCanvas::dragged, this, &MasterPad::on_drag);
  connect(canvas_, &detail::MasterPadCanvas::wheel_turned, this,
          [this](double notches) { moveSelectedHand(Eigen::Vector3d(0.0, 0.0, notches * kWheelStepM)); });

  if (!hands_) {
    // A programming error upstream: say so instead of pretending to move hands.
    setEnabled(false);
    edge_message_->setText(tr("No simulated master: the pad is inactive."));
  }
  selectArm(Arm::left);
}

bool MasterPad::atEdge() const {
  return viewOffset(selected_).cwiseAbs().maxCoeff() >= kRangeM * (1.0 - 1e-9);
}

void MasterPad::selectArm(Arm arm) {
  selected_ = arm;
  arm_buttons_[teleop::index_of(arm)]->setChecked(true);
  if (hands_) {
    const QSignalBlocker blocker(gripper_slider_);
    gripper_slider_->setValue(static_cast<int>(std::lround(qRadiansToDegrees(hands_->gripper(arm)))));
  }
  show_state();
  emit handsChanged();
}

void MasterPad::moveSelectedHand(const Eigen::Vector3d& view_step_m) {
  if (!hands_ || !view_step_m.allFinite()) return;
  const double length = view_step_m.norm();
  const Eigen::Vector3d step = length > kMaxStepM ? Eigen::Vector3d(view_step_m * (kMaxStepM / length)) : view_step_m;
  Eigen::Vector3d& offset = view_offsets_m_[teleop::index_of(selected_)];
  offset = (offset + step).cwiseMax(-kRangeM).cwiseMin(kRangeM);
  // master_p = view_R_masterᵀ · view_p (teleop.md: view_R_m = view_R_master · master_R_m).
  Eigen::Isometry3d master_T_m = start_master_T_m_[teleop::index_of(selected_)];
  master_T_m.translation() += view_R_master_.transpose() * offset;
  hands_->set_pose(selected_, master_T_m);
  show_state();
  emit handsChanged();
}

void MasterPad::setGripper(double gripper_rad) {
  if (!hands_ || !std::isfinite(gripper_rad)) return;
  const double bounded = std::clamp(gripper_rad, 0.0, qDegreesToRadians(kGripperMaxDeg));
  hands_->set_gripper(selected_, bounded);
  {
    const QSignalBlocker blocker(gripper_slider_);
    gripper_slider_->setValue(static_cast<int>(std::lround(qRadiansToDegrees(bounded))));
  }
  show_state();
  emit handsChanged();
}

void MasterPad::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_1: selectArm(Arm::left); break;
    case Qt::Key_2: selectArm(Arm::right); break;
    case Qt::Key_O: setGripper(qDegreesToRadians(kGripperMaxDeg)); break;
    case Qt::Key_C: setGripper(0.0); break;
    default: QWidget::keyPressEvent(event); return;
  }
  event->accept();
}

void MasterPad::on_drag(QPointF pixels, Qt::MouseButton button) {
  if (button == Qt::LeftButton) {
    moveSelectedHand(Eigen::Vector3d(pixels.x(), pixels.y(), 0.0) * kGainMPerPixel);
  } else if (button == Qt::RightButton) {
    // Dragging up pushes the hand forward, like the wheel turned away.
    moveSelectedHand(Eigen::Vector3d(0.0, 0.0, -pixels.y()) * kGainMPerPixel);
  }
}

void MasterPad::show_state() {
  canvas_->show_hands(view_offsets_m_, selected_, kRangeM);
  if (!hands_) return;
  gripper_label_->setText(tr("Gripper %1° (O open, C close)")
                              .arg(detail::fixed(locale(), qRadiansToDegrees(hands_->gripper(selected_)), 0)));
  const bool edge = atEdge();
  edge_message_->setText(edge ? tr("%1 hand at the edge of its ±%2 mm range: move it back.")
                                    .arg(arm_name(selected_), detail::fixed(locale(), kRangeM * kMmPerM, 0))
                              : QString());
  edge_message_->setVisible(edge);
}

}  // namespace lapsurgie::ui
