#include "lapsurgie/ui/calibration/calibration_frame.hpp"

#include <QMetaType>
#include <utility>

namespace lapsurgie::ui::calibration {

QImage display_image_of(const lapsurgie::calibration::GrayImage& gray) {
  if (gray.width <= 0 || gray.height <= 0) return {};
  const QImage wrapped(gray.pixels.data(), gray.width, gray.height, gray.width, QImage::Format_Grayscale8);
  return wrapped.copy();
}

CalibrationFramePtr make_calibration_frame(lapsurgie::calibration::GrayImage gray, std::int64_t steady_ns,
                                           TipSample tip) {
  auto frame = std::make_shared<CalibrationFrame>();
  frame->display = display_image_of(gray);
  frame->gray = std::move(gray);
  frame->steady_ns = steady_ns;
  frame->tip = std::move(tip);
  return frame;
}

CalibrationFrameSource::CalibrationFrameSource(QObject* parent) : QObject(parent) {
  qRegisterMetaType<CalibrationFramePtr>();
}

void CalibrationFrameSource::push(CalibrationFramePtr frame) {
  if (!frame || frame->gray.width <= 0 || frame->gray.height <= 0) return;
  latest_ = std::move(frame);
  emit frameArrived(latest_);
}

}  // namespace lapsurgie::ui::calibration
