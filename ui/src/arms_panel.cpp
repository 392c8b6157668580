#include "lapsurgie/ui/arms_panel.hpp"

#include <QHBoxLayout>

#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/ui/session_pump.hpp"

namespace lapsurgie::ui {

ArmsPanel::ArmsPanel(const teleop::TeleopConfig& config, double warning_band_deg, QWidget* parent)
    : QWidget(parent), warning_rad_(math::deg_to_rad(warning_band_deg)) {
  setObjectName(QStringLiteral("armsPanel"));
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 2, 0, 2);  // the columns' frames are the margin; the height goes to the plots
  for (teleop::Arm arm : teleop::kArms) {
    theta_max_rad_[teleop::index_of(arm)] = config.arm(arm).profile.theta_max;
    auto* column = new ArmColumn(arm, this);
    columns_[teleop::index_of(arm)] = column;
    layout->addWidget(column, 1);
  }
  show_latest();  // until the first record: what a default (disabled) arm shows
}

void ArmsPanel::showTelemetry(const TelemetryBatch& batch) {
  if (!batch.latest) return;
  latest_ = batch.latest;
  show_latest();
}

void ArmsPanel::setWarningBand(double deg) {
  warning_rad_ = math::deg_to_rad(deg);
  show_latest();
}

void ArmsPanel::show_latest() {
  const teleop::TelemetryRecord record = latest_.value_or(teleop::TelemetryRecord{});
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    columns_[i]->showDisplay(arm_display(record.arms[i], theta_max_rad_[i], warning_rad_, locale()));
  }
}

}  // namespace lapsurgie::ui
