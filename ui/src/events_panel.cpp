#include "lapsurgie/ui/events_panel.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollBar>
#include <QStandardItemModel>
#include <QTableView>
#include <QTime>
#include <QVBoxLayout>

#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/ui/session_pump.hpp"

namespace lapsurgie::ui {

namespace {

QString from_std(std::string_view text) {
  return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size()));
}

QString arm_name(const std::optional<teleop::Arm>& arm) {
  return arm ? from_std(teleop::to_string(*arm)) : QStringLiteral("console");
}

bool is_acknowledge_answer(const teleop::Event& event) {
  return event.name == teleop::transition_events::acknowledge_refused ||
         event.name == teleop::transition_events::fault_acknowledged;
}

}  // namespace

// ---- ActiveFaults ---------------------------------------------------------------

void ActiveFaults::on_event(const teleop::Event& event) {
  if (!event.latches) return;
  const QString message = QString::fromStdString(event.message);
  if (event.arm) {
    message_[teleop::index_of(*event.arm)] = message;
  } else {
    console_message_ = message;
  }
}

void ActiveFaults::on_states(const std::array<teleop::ArmState, 2>& states, bool any_fault_latched) {
  // A message is forgotten when its fault ends (a later fault shows its own),
  // not merely while no fault shows yet: the event may arrive a tick before
  // the record that shows the arm in fault.
  for (std::size_t i = 0; i < states.size(); ++i) {
    const bool in_fault = states[i] == teleop::ArmState::fault;
    if (in_fault_[i] && !in_fault) message_[i].reset();
    in_fault_[i] = in_fault;
  }
  if (any_latched_ && !any_fault_latched) console_message_.reset();
  any_latched_ = any_fault_latched;
  console_latched_ = any_fault_latched && !in_fault_[0] && !in_fault_[1];
}

bool ActiveFaults::any() const { return in_fault_[0] || in_fault_[1] || console_latched_; }

QString ActiveFaults::text() const {
  QStringList lines;
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    if (!in_fault_[i]) continue;
    lines << QStringLiteral("%1: %2").arg(from_std(teleop::to_string(arm)),
                                          message_[i].value_or(QObject::tr("in fault")));
  }
  if (console_latched_) {
    lines << QStringLiteral("console: %1").arg(console_message_.value_or(QObject::tr("fault latched")));
  }
  return lines.isEmpty() ? QObject::tr("None") : lines.join(QLatin1Char('\n'));
}

// ---- EventsPanel ----------------------------------------------------------------

EventsPanel::EventsPanel(devices::ConsoleControl& control, QWidget* parent)
    : QWidget(parent),
      control_(control),
      model_(new QStandardItemModel(0, 6, this)),
      table_(new QTableView(this)),
      active_faults_(new QLabel(this)),
      acknowledge_result_(new QLabel(this)),
      acknowledge_(new QPushButton(tr("Acknowledge faults"), this)) {
  setObjectName(QStringLiteral("eventsPanel"));
  model_->setHorizontalHeaderLabels(
      {tr("Arrival"), tr("Session t (s)"), tr("Arm"), tr("Kind"), tr("Event"), tr("Message")});
  table_->setObjectName(QStringLiteral("eventsTable"));
  table_->setModel(model_);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(message_column, QHeaderView::Stretch);

  active_faults_->setObjectName(QStringLiteral("activeFaultsLabel"));
  active_faults_->setWordWrap(true);
  QFont bold = active_faults_->font();
  bold.setBold(true);
  bold.setPointSize(bold.pointSize() + 2);
  active_faults_->setFont(bold);
  acknowledge_result_->setObjectName(QStringLiteral("acknowledgeResultLabel"));
  acknowledge_result_->setWordWrap(true);
  acknowledge_->setObjectName(QStringLiteral("acknowledgeButton"));
  acknowledge_->setToolTip(tr("Ask the supervisor to clear the latched faults whose cause is gone"));
  connect(acknowledge_, &QPushButton::clicked, this, [this] { control_.acknowledge(); });

  auto* faults_row = new QHBoxLayout;
  faults_row->addWidget(new QLabel(tr("<b>Active faults:</b>"), this));
  faults_row->addWidget(active_faults_, 1);
  faults_row->addWidget(acknowledge_);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(faults_row);
  layout->addWidget(acknowledge_result_);
  layout->addWidget(table_, 1);
  show_faults();
}

int EventsPanel::rowCount() const { return model_->rowCount(); }

QString EventsPanel::cellText(int row, int column) const {
  const QStandardItem* item = model_->item(row, column);
  return item ? item->text() : QString();
}

QString EventsPanel::activeFaultsText() const { return active_faults_->text(); }

QString EventsPanel::acknowledgeResultText() const { return acknowledge_result_->text(); }

void EventsPanel::addEvent(const teleop::Event& event) {
  // Follow the newest only if the operator is not reading further up.
  const QScrollBar* scroll = table_->verticalScrollBar();
  const bool at_bottom = scroll->value() >= scroll->maximum();

  QList<QStandardItem*> row{
      new QStandardItem(QTime::currentTime().toString(QStringLiteral("hh:mm:ss.zzz"))),
      new QStandardItem(locale().toString(event.t - session_start_.value_or(0.0), 'f', 3)),
      new QStandardItem(arm_name(event.arm)),
      new QStandardItem(event.latches ? tr("FAULT") : QString()),
      new QStandardItem(QString::fromStdString(event.name)),
      new QStandardItem(QString::fromStdString(event.message)),
  };
  if (event.latches) {
    for (QStandardItem* item : row) {
      item->setBackground(QColor(0xc0, 0x1c, 0x28));
      item->setForeground(QColor(Qt::white));
    }
  }
  model_->appendRow(row);
  if (model_->rowCount() > kMaxRows) model_->removeRows(0, model_->rowCount() - kMaxRows);
  if (at_bottom) table_->scrollToBottom();

  if (is_acknowledge_answer(event)) {
    acknowledge_result_->setText(tr("Acknowledge: %1").arg(QString::fromStdString(event.message)));
  }
  faults_.on_event(event);
  show_faults();
}

void EventsPanel::showTelemetry(const TelemetryBatch& batch) {
  if (!batch.latest) return;
  // The loop clock counts from boot; people read seconds since the session began.
  if (!session_start_ && !batch.records.empty()) session_start_ = batch.records.front().t;
  faults_.on_states({batch.latest->arms[0].state, batch.latest->arms[1].state},
                    batch.latest->any_fault_latched);
  show_faults();
}

void EventsPanel::show_faults() {
  active_faults_->setText(faults_.text());
  acknowledge_->setEnabled(faults_.any());
}

}  // namespace lapsurgie::ui
