#include "lapsurgie/ui/calibration/video_feed_frame_source.hpp"

#include <chrono>
#include <cmath>
#include <cstring>

#include "lapsurgie/ui/video/video_feed.hpp"

namespace lapsurgie::ui::calibration {

lapsurgie::calibration::GrayImage left_eye_gray(const devices::video::StereoFrame& frame) {
  lapsurgie::calibration::GrayImage gray;
  if (frame.format == devices::video::PixelFormat::i420) {
    const auto& eye = frame.left_i420;
    if (eye.y == nullptr || eye.width <= 0 || eye.height <= 0) return gray;
    lapsurgie::calibration::GrayImageView view{eye.y, eye.width, eye.height, eye.y_stride};
    return lapsurgie::calibration::copy_of(view);
  }
  const auto& eye = frame.left_packed;
  if (eye.data == nullptr || eye.width <= 0 || eye.height <= 0) return gray;
  // BGRx bytes are Qt's RGB32 on little-endian machines; Qt's grey conversion
  // weighs the channels as for luma.
  const QImage packed(eye.data, eye.width, eye.height, eye.stride, QImage::Format_RGB32);
  const QImage grey = packed.convertToFormat(QImage::Format_Grayscale8);
  gray.width = grey.width();
  gray.height = grey.height();
  gray.pixels.resize(static_cast<std::size_t>(gray.width) * static_cast<std::size_t>(gray.height));
  for (int row = 0; row < gray.height; ++row) {
    std::memcpy(gray.pixels.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(gray.width),
                grey.constScanLine(row), static_cast<std::size_t>(gray.width));
  }
  return gray;
}

VideoFeedFrameSource::VideoFeedFrameSource(video::VideoFeed& feed, double max_rate_hz, QObject* parent)
    : CalibrationFrameSource(parent), max_rate_hz_(std::isfinite(max_rate_hz) && max_rate_hz > 0.0 ? max_rate_hz
                                                                                                    : kDefaultMaxRateHz) {
  setLabel(feed.sourceLabel().isEmpty() ? tr("video feed — left eye")
                                        : tr("%1 — left eye").arg(feed.sourceLabel()));
  connect(&feed, &video::VideoFeed::frameArrived, this, &VideoFeedFrameSource::takeStereoFrame);
}

void VideoFeedFrameSource::takeStereoFrame(const devices::video::StereoFrame& frame) {
  const std::int64_t now_ns =
      frame.delivered_steady_ns != 0
          ? frame.delivered_steady_ns
          : std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
                .count();
  const auto min_gap_ns = static_cast<std::int64_t>(1e9 / max_rate_hz_);
  if (taken_any_ && now_ns - last_taken_ns_ < min_gap_ns && now_ns >= last_taken_ns_) return;
  auto gray = left_eye_gray(frame);
  if (gray.width <= 0) return;
  taken_any_ = true;
  last_taken_ns_ = now_ns;
  push(make_calibration_frame(std::move(gray), now_ns, tip_provider_ ? tip_provider_() : TipSample{}));
}

}  // namespace lapsurgie::ui::calibration

// Compiled here rather than in the target's combined moc file: this header
// declares lapsurgie::ui::video, which would change how `video::` reads in
// headers the combined file includes after it (preferences.hpp).
#include "lapsurgie/ui/calibration/moc_video_feed_frame_source.cpp"
