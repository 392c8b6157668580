#include "lapsurgie/ui/link_panel.hpp"

#include <QGridLayout>
#include <QLabel>

#include "display_format.hpp"
#include "lapsurgie/ui/session_pump.hpp"

namespace lapsurgie::ui {

namespace {

QString number(std::uint64_t value) { return QString::number(value); }

QString from_std(std::string_view text) {
  return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size()));
}

}  // namespace

LinkPanel::LinkPanel(devices::ConsoleControl& control, QWidget* parent)
    : QWidget(parent), control_(control) {
  setObjectName(QStringLiteral("linkPanel"));
  auto* grid = new QGridLayout(this);
  grid->addWidget(new QLabel(tr("<b>Left</b>"), this), 0, 1);
  grid->addWidget(new QLabel(tr("<b>Right</b>"), this), 0, 2);
  int row = 1;
  for (teleop::Arm arm : teleop::kArms) {
    const QString side = arm == teleop::Arm::left ? QStringLiteral("left") : QStringLiteral("right");
    const int column = 1 + static_cast<int>(teleop::index_of(arm));
    robot_link_[teleop::index_of(arm)] = add_field(tr("Robot link"), side + QStringLiteral("RobotLinkValue"), row, column);
    master_[teleop::index_of(arm)] = add_field(tr("Master"), side + QStringLiteral("MasterValue"), row + 1, column);
  }
  row += 2;
  loop_rate_ = add_field(tr("Loop rate"), QStringLiteral("loopRateValue"), row++);
  lateness_ = add_field(tr("Lateness p99 (1 s)"), QStringLiteral("latenessValue"), row++);
  missed_ = add_field(tr("Missed deadlines"), QStringLiteral("missedDeadlinesValue"), row++);
  robot_state_ = add_field(tr("Robot state"), QStringLiteral("robotStateValue"), row++);
  domain_ = add_field(tr("DDS domain"), QStringLiteral("domainValue"), row++);
  masters_ = add_field(tr("Masters"), QStringLiteral("mastersValue"), row++);
  rejected_ = add_field(tr("Rejected inputs"), QStringLiteral("rejectedInputsValue"), row++);
  measured_deadlines_ =
      add_field(tr("Measured-state deadline misses"), QStringLiteral("measuredDeadlinesValue"), row++);
  gui_lost_ = add_field(tr("Telemetry records the display missed"), QStringLiteral("guiLostValue"), row++);
  grid->setRowStretch(row, 1);
  grid->setColumnStretch(1, 1);
  grid->setColumnStretch(2, 1);
  refreshLinkStatus();
  show_figures();
}

QLabel* LinkPanel::add_field(const QString& caption, const QString& object_name, int row, int column) {
  auto* grid = static_cast<QGridLayout*>(layout());
  if (column == 1) {
    auto* label = new QLabel(caption, this);
    label->setWordWrap(true);  // a long caption takes two lines, not the panel's width
    grid->addWidget(label, row, 0);
  }
  auto* value = new QLabel(detail::kNoValue, this);
  value->setObjectName(object_name);
  value->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // Per-arm fields take one column; console-wide ones span both.
  const bool per_arm = object_name.startsWith(QLatin1String("left")) ||
                       object_name.startsWith(QLatin1String("right"));
  value->setWordWrap(true);  // e.g. the masters' description: two lines, not a wider panel
  grid->addWidget(value, row, column, 1, per_arm ? 1 : 2);
  return value;
}

QString LinkPanel::fieldText(const QString& object_name) const {
  const auto* label = findChild<QLabel*>(object_name);
  return label ? label->text() : QString();
}

void LinkPanel::showTelemetry(const TelemetryBatch& batch) {
  figures_.add(batch.records);
  gui_lost_total_ += batch.lost;
  if (!since_status_.isValid() || since_status_.elapsed() >= kStatusPeriodMs) refreshLinkStatus();
  show_figures();
}

void LinkPanel::refreshLinkStatus() {
  status_ = control_.link_status();
  since_status_.start();
  domain_->setText(QString::number(status_.domain_id));
  masters_->setText(QString::fromStdString(status_.master_description));
  rejected_->setText(number(status_.rejected_inputs));
  measured_deadlines_->setText(number(status_.deadline_missed));
}

void LinkPanel::show_figures() {
  const QLocale here = locale();
  const double configured =
      status_.configured_loop_rate > 0.0 ? status_.configured_loop_rate : control_.config().loop_rate;
  const std::optional<double> rate = figures_.loop_rate_hz();
  loop_rate_->setText(tr("%1 Hz (configured %2 Hz%3)")
                          .arg(rate ? detail::fixed(here, *rate, 1) : detail::kNoValue,
                               detail::fixed(here, configured, 0),
                               status_.loop_realtime ? tr(", real-time") : tr(", not real-time")));
  const std::optional<double> p99 = figures_.lateness_p99_s();
  lateness_->setText(p99 ? detail::fixed(here, *p99 * 1000.0, 3) + QStringLiteral(" ms") : detail::kNoValue);
  gui_lost_->setText(number(gui_lost_total_));
  const std::optional<teleop::TelemetryRecord>& latest = figures_.latest();
  if (!latest) return;
  missed_->setText(number(latest->missed_deadlines));
  robot_state_->setText(from_std(teleop::to_string(latest->robot)));
  for (teleop::Arm arm : teleop::kArms) {
    const teleop::ArmTelemetry& telemetry = latest->arms[teleop::index_of(arm)];
    robot_link_[teleop::index_of(arm)]->setText(robot_link_text(telemetry, here));
    master_[teleop::index_of(arm)]->setText(master_text(telemetry, here));
  }
}

}  // namespace lapsurgie::ui
