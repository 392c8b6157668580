#pragma once
// One G1 arm joint as a compact horizontal bar: the track spans the joint's
// URDF range [lower, upper] (numbers under its ends) with the near-limit
// bands tinted at both ends, a fill from zero to the measured q coloured by
// its level, a thick marker at the measured q, a thin one at the commanded
// q, and the level's word (on its colour) between the range numbers. The
// figures are also its properties and accessible text, so tests and screen
// readers read them without pixels.

#include <QString>
#include <QWidget>

#include "lapsurgie/ui/robot_display.hpp"

namespace lapsurgie::ui::detail {

class JointBar : public QWidget {
  Q_OBJECT
  Q_PROPERTY(QString jointName READ jointName)
  Q_PROPERTY(bool valid READ valid)
  Q_PROPERTY(bool stale READ stale)
  Q_PROPERTY(double lowerDeg READ lowerDeg)
  Q_PROPERTY(double upperDeg READ upperDeg)
  Q_PROPERTY(double measuredDeg READ measuredDeg)
  Q_PROPERTY(double commandedDeg READ commandedDeg)
  Q_PROPERTY(QString valueText READ valueText)
  /// "normal" / "warning" / "limit" (joint_level_name).
  Q_PROPERTY(QString levelName READ levelName)
  /// The word drawn under the bar: "", "near limit", "AT LIMIT" (joint_level_text).
  Q_PROPERTY(QString levelText READ levelText)

 public:
  explicit JointBar(QWidget* parent = nullptr);

  /// `stale`: from a silent bridge's last state, drawn in greys. Repaints only on change.
  void show_joint(const JointDisplay& joint, bool stale);

  [[nodiscard]] QString jointName() const { return joint_.name; }
  [[nodiscard]] bool valid() const { return joint_.valid; }
  [[nodiscard]] bool stale() const { return stale_; }
  [[nodiscard]] double lowerDeg() const { return joint_.lower_deg; }
  [[nodiscard]] double upperDeg() const { return joint_.upper_deg; }
  [[nodiscard]] double measuredDeg() const { return joint_.measured_deg; }
  [[nodiscard]] double commandedDeg() const { return joint_.commanded_deg; }
  [[nodiscard]] QString valueText() const { return joint_.value_text; }
  [[nodiscard]] QString levelName() const { return joint_level_name(joint_.level); }
  [[nodiscard]] QString levelText() const { return joint_.valid ? joint_level_text(joint_.level) : QString(); }
  [[nodiscard]] JointLevel level() const { return joint_.level; }

  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  /// x of `deg` on a track from `left` to `right` (clamped to the track).
  [[nodiscard]] double x_of(double deg, double left, double right) const;

  JointDisplay joint_;
  bool stale_ = false;
  bool shown_once_ = false;
};

}  // namespace lapsurgie::ui::detail
