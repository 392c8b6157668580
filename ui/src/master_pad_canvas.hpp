#pragma once
// The master pad's drawing: both hands in the view plane (x right, y down, as
// in the endoscope image; the circle shrinks as the hand goes forward), the
// selected one highlighted. It turns mouse drags and wheel turns into
// signals in pixels and notches; the pad decides what they mean.

#include <Eigen/Core>
#include <QPointF>
#include <QWidget>
#include <array>

#include "lapsurgie/teleop/types.hpp"

class QPainter;

namespace lapsurgie::ui::detail {

class MasterPadCanvas : public QWidget {
  Q_OBJECT

 public:
  explicit MasterPadCanvas(QWidget* parent = nullptr);

  /// What to draw: each hand's offset from its start (m, view frame), within ±`range_m`.
  void show_hands(const std::array<Eigen::Vector3d, 2>& view_offsets_m, teleop::Arm selected, double range_m);

  [[nodiscard]] QSize sizeHint() const override { return {420, 240}; }
  [[nodiscard]] QSize minimumSizeHint() const override { return {240, 140}; }

 signals:
  /// The mouse moved by `pixels` since the last event with `button` held.
  void dragged(QPointF pixels, Qt::MouseButton button);
  /// The wheel turned by `notches` (positive: away from the user).
  void wheel_turned(double notches);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void paint_hand(QPainter& painter, const QRectF& box, teleop::Arm arm) const;

  std::array<Eigen::Vector3d, 2> view_offsets_m_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  teleop::Arm selected_ = teleop::Arm::left;
  double range_m_ = 0.15;
  Qt::MouseButton drag_button_ = Qt::NoButton;
  QPointF last_position_;
};

}  // namespace lapsurgie::ui::detail
