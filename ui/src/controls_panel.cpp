#include "lapsurgie/ui/controls_panel.hpp"

#include <QButtonGroup>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QShortcut>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <cmath>

#include "lapsurgie/ui/session_pump.hpp"

namespace lapsurgie::ui {

namespace {

constexpr double kMinScale = 0.05;
constexpr double kMaxScale = 1.0;

QString indicator_style(bool pressed) {
  return pressed ? QStringLiteral("QLabel { background: #f0b000; color: black; border: 2px solid black;"
                                  " padding: 6px; font-weight: bold; }")
                 : QStringLiteral("QLabel { color: palette(text); border: 2px solid gray; padding: 6px; }");
}

}  // namespace

ControlsPanel::ControlsPanel(devices::ConsoleControl& control, const Preferences& preferences,
                             QWidget* parent)
    : QWidget(parent), control_(control), preferences_(preferences) {
  setObjectName(QStringLiteral("controlsPanel"));

  // ---- engage ----------------------------------------------------------------
  auto* engage_box = new QGroupBox(tr("Engage"), this);
  auto* engage_grid = new QGridLayout(engage_box);
  for (teleop::Arm arm : teleop::kArms) {
    const std::size_t i = teleop::index_of(arm);
    const bool left = arm == teleop::Arm::left;
    // The shortcut on a second line: the dock stays narrow on a 1366-px screen (docs/gui.md).
    engage_[i] = add_button(left ? tr("Engage left\n(Ctrl+L)") : tr("Engage right\n(Ctrl+R)"),
                            left ? QStringLiteral("engageLeftButton") : QStringLiteral("engageRightButton"));
    disengage_[i] = add_button(left ? tr("Disengage left") : tr("Disengage right"),
                               left ? QStringLiteral("disengageLeftButton")
                                    : QStringLiteral("disengageRightButton"));
    connect(engage_[i], &QPushButton::clicked, this, [this, arm] { engage(arm, true); });
    connect(disengage_[i], &QPushButton::clicked, this, [this, arm] { engage(arm, false); });
    engage_grid->addWidget(engage_[i], 0, static_cast<int>(i));
    engage_grid->addWidget(disengage_[i], 1, static_cast<int>(i));
  }
  engage_both_ = add_button(tr("Engage both\n(Ctrl+B)"), QStringLiteral("engageBothButton"));
  disengage_both_ = add_button(tr("Disengage both\n(Esc)"), QStringLiteral("disengageBothButton"));
  connect(engage_both_, &QPushButton::clicked, this, [this] { engage(std::nullopt, true); });
  connect(disengage_both_, &QPushButton::clicked, this, [this] { engage(std::nullopt, false); });
  engage_grid->addWidget(engage_both_, 2, 0);
  engage_grid->addWidget(disengage_both_, 2, 1);

  // Window-wide, so they work whichever widget of the console has focus.
  const auto add_shortcut = [this](const QKeySequence& keys, auto action) {
    auto* shortcut = new QShortcut(keys, this);
    shortcut->setContext(Qt::WindowShortcut);
    connect(shortcut, &QShortcut::activated, this, action);
  };
  add_shortcut(QKeySequence(Qt::CTRL | Qt::Key_L), [this] { engage(teleop::Arm::left, true); });
  add_shortcut(QKeySequence(Qt::CTRL | Qt::Key_R), [this] { engage(teleop::Arm::right, true); });
  add_shortcut(QKeySequence(Qt::CTRL | Qt::Key_B), [this] { engage(std::nullopt, true); });
  add_shortcut(QKeySequence(Qt::Key_Escape), [this] { engage(std::nullopt, false); });

  // ---- motion ----------------------------------------------------------------
  auto* motion_box = new QGroupBox(tr("Motion"), this);
  auto* motion_grid = new QGridLayout(motion_box);
  scale_ = new QDoubleSpinBox(motion_box);
  scale_->setObjectName(QStringLiteral("scaleSpinBox"));
  scale_->setRange(kMinScale, kMaxScale);
  scale_->setSingleStep(0.05);
  scale_->setDecimals(2);
  scale_->setKeyboardTracking(false);  // one request per committed value, not per keystroke
  show_scale(control_.config().scale);
  connect(scale_, &QDoubleSpinBox::valueChanged, this, &ControlsPanel::request_scale);
  scale_error_ = new QLabel(motion_box);
  scale_error_->setObjectName(QStringLiteral("scaleErrorLabel"));
  scale_error_->setStyleSheet(QStringLiteral("QLabel { color: #c01c28; font-weight: bold; }"));
  scale_error_->setWordWrap(true);
  relative_ = new QRadioButton(tr("Relative"), motion_box);
  relative_->setObjectName(QStringLiteral("relativeOrientationButton"));
  absolute_ = new QRadioButton(tr("Absolute"), motion_box);
  absolute_->setObjectName(QStringLiteral("absoluteOrientationButton"));
  auto* orientation_group = new QButtonGroup(this);
  orientation_group->addButton(relative_);
  orientation_group->addButton(absolute_);
  (control_.config().absolute_orientation ? absolute_ : relative_)->setChecked(true);
  connect(relative_, &QRadioButton::clicked, this, [this] { control_.set_absolute_orientation(false); });
  connect(absolute_, &QRadioButton::clicked, this, [this] { control_.set_absolute_orientation(true); });
  motion_grid->addWidget(new QLabel(tr("Scale"), motion_box), 0, 0);
  motion_grid->addWidget(scale_, 0, 1, 1, 2);
  motion_grid->addWidget(scale_error_, 1, 0, 1, 3);
  motion_grid->addWidget(new QLabel(tr("Orientation"), motion_box), 2, 0);
  motion_grid->addWidget(relative_, 2, 1);
  motion_grid->addWidget(absolute_, 2, 2);

  // ---- pedals ----------------------------------------------------------------
  auto* pedals_box = new QGroupBox(tr("Pedals (as the loop sees them)"), this);
  auto* pedals_outer = new QVBoxLayout(pedals_box);
  auto* pedals_row = new QGridLayout();  // two per row: narrow enough for a laptop's dock
  pedals_outer->addLayout(pedals_row);
  for (Pedal pedal : kPedals) {
    auto* indicator = new QLabel(pedals_box);
    indicator->setAlignment(Qt::AlignCenter);
    pedal_indicators_[static_cast<std::size_t>(pedal)] = indicator;
    const int index = static_cast<int>(pedal);
    pedals_row->addWidget(indicator, index / 2, index % 2);
  }
  pedal_indicators_[0]->setObjectName(QStringLiteral("clutchIndicator"));
  pedal_indicators_[1]->setObjectName(QStringLiteral("operatorPresentIndicator"));
  pedal_indicators_[2]->setObjectName(QStringLiteral("cameraIndicator"));
  show_pedals(teleop::Pedals{});
  // A surgeon at a dVRK console uses its pedals: say that the keys do nothing.
  auto* keyboard_note = new QLabel(control_.keyboard_pedals_count()
                                       ? tr("The pedal keys stand in for the pedals (held keys are let go when "
                                            "this window stops responding).")
                                       : tr("The pedal keys do not count: only the dVRK's pedals do (the "
                                            "configuration's \"pedals\" is \"dvrk\")."),
                                   pedals_box);
  keyboard_note->setObjectName(QStringLiteral("keyboardPedalsNote"));
  keyboard_note->setWordWrap(true);
  pedals_outer->addWidget(keyboard_note);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(engage_box);
  layout->addWidget(motion_box);
  layout->addWidget(pedals_box);
  layout->addStretch(1);
}

QPushButton* ControlsPanel::add_button(const QString& text, const QString& object_name) {
  auto* button = new QPushButton(text, this);
  button->setObjectName(object_name);
  button->setMinimumHeight(button->fontMetrics().height() * 5 / 2);  // a big target, at any DPI
  return button;
}

void ControlsPanel::engage(std::optional<teleop::Arm> arm, bool engage) {
  if (arm) {
    control_.request_engage(*arm, engage);
    return;
  }
  for (teleop::Arm each : teleop::kArms) control_.request_engage(each, engage);
}

void ControlsPanel::request_scale(double scale) {
  const Expected<bool> accepted = control_.set_scale(scale);
  if (!accepted) {
    scale_error_->setText(tr("Scale not changed: %1").arg(QString::fromStdString(accepted.error().message)));
    requested_scale_.reset();
    return;
  }
  scale_error_->clear();
  requested_scale_ = scale;
  batches_since_request_ = 0;
}

void ControlsPanel::show_scale(double scale) {
  const QSignalBlocker quiet(scale_);  // showing is not requesting
  scale_->setValue(scale);
}

void ControlsPanel::showTelemetry(const TelemetryBatch& batch) {
  if (!batch.latest) return;
  show_pedals(batch.latest->pedals);
  const double in_use = batch.latest->scale;
  if (requested_scale_) {
    // Until the loop applies the request, keep showing it rather than flicker back.
    const bool applied = std::abs(in_use - *requested_scale_) < 1e-9;
    if (!applied && ++batches_since_request_ < kScaleConfirmBatches) return;
    requested_scale_.reset();
  }
  const bool operator_typing = scale_->text() != scale_->textFromValue(scale_->value());
  if (in_use > 0.0 && !operator_typing) show_scale(in_use);
}

void ControlsPanel::setPreferences(const Preferences& preferences) {
  preferences_ = preferences;
  show_pedals(shown_pedals_.value_or(teleop::Pedals{}));
}

void ControlsPanel::show_pedals(const teleop::Pedals& pedals) {
  const bool same = shown_pedals_ && shown_pedals_->clutch == pedals.clutch &&
                    shown_pedals_->operator_present == pedals.operator_present &&
                    shown_pedals_->camera == pedals.camera;
  for (Pedal pedal : kPedals) {
    QLabel* indicator = pedal_indicators_[static_cast<std::size_t>(pedal)];
    const bool pressed = pedal_pressed(pedals, pedal);
    indicator->setText(QStringLiteral("%1\n%2").arg(pedal_label(preferences_, pedal),
                                                    pressed ? tr("PRESSED") : tr("released")));
    if (!same) {
      indicator->setProperty("pressed", pressed);
      indicator->setStyleSheet(indicator_style(pressed));
    }
  }
  shown_pedals_ = pedals;
}

}  // namespace lapsurgie::ui
