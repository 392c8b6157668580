#pragma once
// A camera image fitted into the widget at its aspect, with an overlay
// painted in image pixels (the painter is transformed; pens are cosmetic).

#include <QPainter>
#include <QRectF>
#include <QWidget>
#include <functional>

#include "lapsurgie/ui/calibration/calibration_frame.hpp"

namespace lapsurgie::ui::calibration {

/// Paints over the image; coordinates are the image's pixels.
using ImageOverlay = std::function<void(QPainter& painter)>;

class CalibrationImageView : public QWidget {
  Q_OBJECT

 public:
  explicit CalibrationImageView(QWidget* parent = nullptr);

  void setFrame(CalibrationFramePtr frame);
  [[nodiscard]] const CalibrationFramePtr& frame() const { return frame_; }
  void setOverlay(ImageOverlay overlay);
  /// Where the image is drawn now, in widget pixels (empty without a frame).
  [[nodiscard]] QRectF imageRect() const;
  /// Frames painted so far (tests wait on it).
  [[nodiscard]] int paintedFrames() const { return painted_; }

  [[nodiscard]] QSize sizeHint() const override { return {640, 480}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  CalibrationFramePtr frame_;
  ImageOverlay overlay_;
  int painted_ = 0;
};

}  // namespace lapsurgie::ui::calibration
