#include "master_pad_canvas.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>

#include "display_format.hpp"

namespace lapsurgie::ui::detail {
namespace {

constexpr double kMargin = 8.0;
constexpr double kTextHeight = 20.0;
constexpr double kHandRadius = 14.0;  // px, at depth 0
constexpr double kMmPerM = 1000.0;

bool at_edge(const Eigen::Vector3d& offset, double range_m) {
  return offset.cwiseAbs().maxCoeff() >= range_m * (1.0 - 1e-9);
}

}  // namespace

MasterPadCanvas::MasterPadCanvas(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("masterPadCanvas"));
  // Keys pressed here (1, 2, O, C) go on to the pad.
  setFocusPolicy(Qt::ClickFocus);
  setCursor(Qt::OpenHandCursor);
  setToolTip(tr("Left drag: move the hand right/down as in the image. "
                "Wheel or right drag: move it forward/back."));
}

void MasterPadCanvas::show_hands(const std::array<Eigen::Vector3d, 2>& view_offsets_m, teleop::Arm selected,
                                 double range_m) {
  view_offsets_m_ = view_offsets_m;
  selected_ = selected;
  range_m_ = range_m;
  update();
}

void MasterPadCanvas::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), palette().base());
  const double half_width = width() / 2.0;
  for (teleop::Arm arm : teleop::kArms) {
    const double left = arm == teleop::Arm::left ? 0.0 : half_width;
    paint_hand(painter, QRectF(left + kMargin, kMargin, half_width - 2 * kMargin, height() - 2 * kMargin - kTextHeight),
               arm);
  }
}

void MasterPadCanvas::paint_hand(QPainter& painter, const QRectF& box, teleop::Arm arm) const {
  const Eigen::Vector3d& offset = view_offsets_m_[teleop::index_of(arm)];
  const bool selected = arm == selected_;
  const bool edge = at_edge(offset, range_m_);
  // The box is the hand's range; its border turns red at the edge.
  painter.setBrush(Qt::NoBrush);
  painter.setPen(QPen(edge ? QColor(Qt::red) : palette().mid().color(), edge ? 3.0 : 1.0));
  painter.drawRect(box);
  painter.setPen(QPen(palette().mid().color(), 1.0, Qt::DotLine));
  painter.drawLine(QPointF(box.center().x(), box.top()), QPointF(box.center().x(), box.bottom()));
  painter.drawLine(QPointF(box.left(), box.center().y()), QPointF(box.right(), box.center().y()));

  const QPointF centre(box.center().x() + offset.x() / range_m_ * box.width() / 2.0,
                       box.center().y() + offset.y() / range_m_ * box.height() / 2.0);
  // Forward is away from the viewer: the hand looks smaller.
  const double radius = kHandRadius * std::clamp(1.0 - 0.5 * offset.z() / range_m_, 0.4, 1.6);
  painter.setBrush(selected ? palette().highlight() : palette().button());
  painter.setPen(QPen(selected ? palette().highlightedText().color() : palette().buttonText().color(),
                      selected ? 3.0 : 1.0));
  painter.drawEllipse(centre, radius, radius);
  painter.setPen(selected ? palette().highlightedText().color() : palette().buttonText().color());
  painter.drawText(QRectF(centre.x() - radius, centre.y() - radius, 2 * radius, 2 * radius), Qt::AlignCenter,
                   arm == teleop::Arm::left ? tr("L") : tr("R"));

  const QLocale number_locale = locale();
  const QString text = tr("%1: x %2  y %3  z %4 mm")
                           .arg(arm == teleop::Arm::left ? tr("Left") : tr("Right"),
                                fixed(number_locale, offset.x() * kMmPerM, 1),
                                fixed(number_locale, offset.y() * kMmPerM, 1),
                                fixed(number_locale, offset.z() * kMmPerM, 1));
  QFont font = painter.font();
  font.setBold(selected);
  painter.setFont(font);
  painter.setPen(palette().text().color());
  painter.drawText(QRectF(box.left(), box.bottom(), box.width(), kTextHeight + kMargin), Qt::AlignCenter, text);
}

void MasterPadCanvas::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton && event->button() != Qt::RightButton) {
    QWidget::mousePressEvent(event);
    return;
  }
  drag_button_ = event->button();
  last_position_ = event->position();
  setCursor(Qt::ClosedHandCursor);
  event->accept();
}

void MasterPadCanvas::mouseMoveEvent(QMouseEvent* event) {
  if (drag_button_ == Qt::NoButton || !(event->buttons() & drag_button_)) return;
  const QPointF moved = event->position() - last_position_;
  last_position_ = event->position();
  emit dragged(moved, drag_button_);
  event->accept();
}

void MasterPadCanvas::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() == drag_button_) {
    drag_button_ = Qt::NoButton;
    setCursor(Qt::OpenHandCursor);
  }
  event->accept();
}

void MasterPadCanvas::wheelEvent(QWheelEvent* event) {
  // 120 units = one notch (QWheelEvent::angleDelta); high-resolution wheels send fractions.
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0.0) emit wheel_turned(notches);
  event->accept();
}

}  // namespace lapsurgie::ui::detail
