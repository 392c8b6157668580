#include "lapsurgie/ui/calibration/calibration_image_view.hpp"

#include <QPaintEvent>
#include <utility>

namespace lapsurgie::ui::calibration {

CalibrationImageView::CalibrationImageView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(320, 240);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void CalibrationImageView::setFrame(CalibrationFramePtr frame) {
  frame_ = std::move(frame);
  update();
}

void CalibrationImageView::setOverlay(ImageOverlay overlay) {
  overlay_ = std::move(overlay);
  update();
}

QRectF CalibrationImageView::imageRect() const {
  if (!frame_ || frame_->display.isNull()) return {};
  QSizeF size = frame_->display.size();
  size.scale(QSizeF(width(), height()), Qt::KeepAspectRatio);
  return {(width() - size.width()) / 2.0, (height() - size.height()) / 2.0, size.width(), size.height()};
}

void CalibrationImageView::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), Qt::black);
  const QRectF target = imageRect();
  if (target.isEmpty()) {
    painter.setPen(Qt::white);
    painter.drawText(rect(), Qt::AlignCenter, tr("waiting for camera images…"));
    return;
  }
  painter.setRenderHint(QPainter::SmoothPixmapTransform);
  painter.drawImage(target, frame_->display);
  ++painted_;
  if (!overlay_) return;
  painter.setRenderHint(QPainter::Antialiasing);
  const double scale = target.width() / frame_->display.width();
  painter.translate(target.topLeft());
  painter.scale(scale, scale);
  painter.setClipRect(QRectF(0, 0, frame_->display.width(), frame_->display.height()));
  overlay_(painter);
}

}  // namespace lapsurgie::ui::calibration
