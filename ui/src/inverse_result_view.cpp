#include "lapsurgie/ui/inverse_result_view.hpp"

#include <QFormLayout>
#include <QLabel>

#include "display_format.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"

namespace lapsurgie::ui {
namespace {

constexpr int kAngleDecimals = 2;
constexpr int kLengthDecimals = 2;
constexpr int kQuaternionDecimals = 4;

QLabel* value_label(const char* object_name, QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setObjectName(QString::fromLatin1(object_name));
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

// Colour backs up the status word; it never replaces it (colour-blind users,
// monochrome screenshots in reports).
QString status_style(kinematics::Status status) {
  const char* background = "#5e35b1";  // invalid: violet, distinct from red
  const char* foreground = "white";
  switch (status) {
    case kinematics::Status::ok: background = "#2e7d32"; break;
    case kinematics::Status::limited: background = "#f9a825"; foreground = "black"; break;
    case kinematics::Status::unreachable: background = "#c62828"; break;
    case kinematics::Status::invalid: break;
  }
  return QStringLiteral("QLabel { background: %1; color: %2; font-weight: bold; "
                        "padding: 2px 10px; border-radius: 3px; }")
      .arg(QLatin1String(background), QLatin1String(foreground));
}

}  // namespace

InverseResultView::InverseResultView(QWidget* parent)
    : QGroupBox(tr("Inverse mapping (tip target → handle, wrist)"), parent),
      status_(value_label("resultStatus", this)),
      theta1_(value_label("resultTheta1", this)),
      theta2_(value_label("resultTheta2", this)),
      insertion_(value_label("resultInsertion", this)),
      position_residual_(value_label("resultPositionResidual", this)),
      orientation_residual_(value_label("resultOrientationResidual", this)),
      iterations_(value_label("resultIterations", this)),
      message_(value_label("resultMessage", this)),
      handle_position_(value_label("resultHandlePosition", this)),
      handle_quaternion_(value_label("resultHandleQuaternion", this)),
      wrist_position_(value_label("resultWristPosition", this)),
      wrist_quaternion_(value_label("resultWristQuaternion", this)) {
  setObjectName(QStringLiteral("inverseResult"));
  status_->setSizePolicy(QSizePolicy::Maximum, QSizePolicy::Preferred);
  message_->setWordWrap(true);

  auto* form = new QFormLayout(this);
  form->addRow(tr("Status"), status_);
  form->addRow(tr("θ1 (°)"), theta1_);
  form->addRow(tr("θ2 (°)"), theta2_);
  form->addRow(tr("Insertion depth (mm)"), insertion_);
  form->addRow(tr("Position residual (mm)"), position_residual_);
  form->addRow(tr("Orientation residual (°)"), orientation_residual_);
  form->addRow(tr("Iterations"), iterations_);
  form->addRow(tr("Message"), message_);
  form->addRow(tr("Handle 1 position (mm)"), handle_position_);
  form->addRow(tr("Handle 1 quaternion (x, y, z, w)"), handle_quaternion_);
  form->addRow(tr("Wrist (ee) position (mm)"), wrist_position_);
  form->addRow(tr("Wrist (ee) quaternion (x, y, z, w)"), wrist_quaternion_);
}

void InverseResultView::show_result(const InverseDisplay& result) {
  const QLocale loc = locale();
  status_->setText(QString::fromUtf8(kinematics::to_string(result.status)));
  status_->setStyleSheet(status_style(result.status));
  theta1_->setText(detail::fixed(loc, result.theta1_deg, kAngleDecimals));
  theta2_->setText(detail::fixed(loc, result.theta2_deg, kAngleDecimals));
  insertion_->setText(detail::fixed(loc, result.insertion_mm, kLengthDecimals));
  position_residual_->setText(detail::significant(loc, result.position_residual_mm));
  orientation_residual_->setText(detail::significant(loc, result.orientation_residual_deg));
  iterations_->setText(loc.toString(result.iterations));
  message_->setText(result.message.isEmpty() ? detail::kNoValue : result.message);

  const auto show_pose = [&loc](const std::optional<PoseDisplay>& pose, QLabel* position,
                                QLabel* quaternion) {
    position->setText(pose ? detail::fixed_tuple(loc, pose->position_mm, kLengthDecimals)
                           : detail::kNoValue);
    quaternion->setText(pose ? detail::fixed_tuple(loc, pose->quaternion_xyzw, kQuaternionDecimals)
                             : detail::kNoValue);
  };
  show_pose(result.handle, handle_position_, handle_quaternion_);
  show_pose(result.wrist, wrist_position_, wrist_quaternion_);
}

}  // namespace lapsurgie::ui
