#include "lapsurgie/ui/tip_target_editor.hpp"

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

namespace lapsurgie::ui {
namespace {

constexpr double kPositionRangeMm = 1000.0;
constexpr double kAngleRangeDeg = 180.0;
constexpr int kDecimals = 3;  // µm and millidegrees: finer than any display

QDoubleSpinBox* field(const QString& object_name, double range, const QString& suffix,
                      QWidget* parent) {
  auto* spin = new QDoubleSpinBox(parent);
  spin->setObjectName(object_name);
  spin->setRange(-range, range);
  spin->setDecimals(kDecimals);
  spin->setSuffix(suffix);
  spin->setAccelerated(true);
  // Solve on Enter or focus change, not on every keystroke of a half-typed number.
  spin->setKeyboardTracking(false);
  spin->setAlignment(Qt::AlignRight);
  return spin;
}

// One grid row: the row's name, then three labelled fields, so that the
// fields of all rows line up in columns.
void add_row(QGridLayout* grid, int row, QLabel* name, const std::array<QDoubleSpinBox*, 3>& fields,
             const std::array<QString, 3>& labels) {
  grid->addWidget(name, row, 0);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    auto* label = new QLabel(labels[i], name->parentWidget());
    label->setBuddy(fields[i]);
    label->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    const int column = 1 + 2 * static_cast<int>(i);
    grid->addWidget(label, row, column);
    grid->addWidget(fields[i], row, column + 1);
    grid->setColumnStretch(column + 1, 1);
  }
}

}  // namespace

TipTargetEditor::TipTargetEditor(QWidget* parent)
    : QGroupBox(tr("Tool-tip target and port"), parent),
      solve_(new QPushButton(tr("&Solve"), this)) {
  setObjectName(QStringLiteral("tipTargetEditor"));
  const QString mm = tr(" mm");
  const QString deg = tr(" °");
  tip_position_ = {field(QStringLiteral("tipX"), kPositionRangeMm, mm, this),
                   field(QStringLiteral("tipY"), kPositionRangeMm, mm, this),
                   field(QStringLiteral("tipZ"), kPositionRangeMm, mm, this)};
  roll_pitch_yaw_ = {field(QStringLiteral("tipRoll"), kAngleRangeDeg, deg, this),
                     field(QStringLiteral("tipPitch"), kAngleRangeDeg, deg, this),
                     field(QStringLiteral("tipYaw"), kAngleRangeDeg, deg, this)};
  rcm_ = {field(QStringLiteral("rcmX"), kPositionRangeMm, mm, this),
          field(QStringLiteral("rcmY"), kPositionRangeMm, mm, this),
          field(QStringLiteral("rcmZ"), kPositionRangeMm, mm, this)};
  solve_->setObjectName(QStringLiteral("solveButton"));

  const QString orientation_help =
      tr("Tip orientation in the base frame, degrees: base_R_tt = Rz(yaw) · Ry(pitch) · Rx(roll).\n"
         "With θ1 = θ2 = 0 the tip's x axis points along the shaft.");
  for (QDoubleSpinBox* spin : roll_pitch_yaw_) {
    spin->setToolTip(orientation_help);
    spin->setWrapping(true);  // −180° and 180° are the same orientation
  }

  auto* orientation_label = new QLabel(tr("Tip orientation"), this);
  orientation_label->setToolTip(orientation_help);
  auto* grid = new QGridLayout;
  add_row(grid, 0, new QLabel(tr("Tip position"), this), tip_position_, {tr("x"), tr("y"), tr("z")});
  add_row(grid, 1, orientation_label, roll_pitch_yaw_, {tr("roll"), tr("pitch"), tr("yaw")});
  add_row(grid, 2, new QLabel(tr("RCM (port)"), this), rcm_, {tr("x"), tr("y"), tr("z")});

  auto* buttons = new QHBoxLayout;
  buttons->addStretch(1);
  buttons->addWidget(solve_);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(grid);
  layout->addLayout(buttons);

  for (const auto* group : {&tip_position_, &roll_pitch_yaw_, &rcm_}) {
    for (QDoubleSpinBox* spin : *group) {
      connect(spin, &QDoubleSpinBox::valueChanged, this, &TipTargetEditor::announce);
    }
  }
  connect(solve_, &QPushButton::clicked, this, &TipTargetEditor::announce);
}

void TipTargetEditor::set_target(const TipTargetInput& target) {
  const auto show = [](QDoubleSpinBox* spin, double value) {
    const QSignalBlocker quiet(spin);
    spin->setValue(value);
  };
  for (std::size_t i = 0; i < 3; ++i) {
    show(tip_position_[i], target.tip_position_mm[i]);
    show(rcm_[i], target.rcm_mm[i]);
  }
  show(roll_pitch_yaw_[0], target.roll_deg);
  show(roll_pitch_yaw_[1], target.pitch_deg);
  show(roll_pitch_yaw_[2], target.yaw_deg);
}

TipTargetInput TipTargetEditor::target() const {
  TipTargetInput target;
  for (std::size_t i = 0; i < 3; ++i) {
    target.tip_position_mm[i] = tip_position_[i]->value();
    target.rcm_mm[i] = rcm_[i]->value();
  }
  target.roll_deg = roll_pitch_yaw_[0]->value();
  target.pitch_deg = roll_pitch_yaw_[1]->value();
  target.yaw_deg = roll_pitch_yaw_[2]->value();
  return target;
}

void TipTargetEditor::announce() { emit target_entered(target()); }

}  // namespace lapsurgie::ui
