#pragma once
// The wizards' frames from the console's video feed: the left eye of each
// stereo frame (the Y plane of I420, or BGRx turned grey), at most
// `max_rate_hz` frames a second (the wizards need ≤ 10), with the tip pose
// the console computes at that moment (registration).

#include <QObject>
#include <cstdint>
#include <functional>

#include "lapsurgie/devices/video/stereo_frame.hpp"
#include "lapsurgie/ui/calibration/calibration_frame.hpp"

namespace lapsurgie::ui::video {
class VideoFeed;
}

namespace lapsurgie::ui::calibration {

/// The left eye of a stereo frame as grey pixels (a copy: the frame's
/// memory goes back to the pipeline). Empty when the frame has no left eye.
lapsurgie::calibration::GrayImage left_eye_gray(const devices::video::StereoFrame& frame);

class VideoFeedFrameSource : public CalibrationFrameSource {
  Q_OBJECT

 public:
  static constexpr double kDefaultMaxRateHz = 10.0;
  /// Asked for the tip pose whenever a frame is taken (GUI thread).
  using TipProvider = std::function<TipSample()>;

  explicit VideoFeedFrameSource(video::VideoFeed& feed, double max_rate_hz = kDefaultMaxRateHz,
                                QObject* parent = nullptr);

  void setTipProvider(TipProvider provider) { tip_provider_ = std::move(provider); }
  [[nodiscard]] double maxRateHz() const { return max_rate_hz_; }

 public slots:
  /// A stereo frame from the feed: taken unless it came sooner than
  /// 1 / max_rate_hz after the last one taken.
  void takeStereoFrame(const lapsurgie::devices::video::StereoFrame& frame);

 private:
  double max_rate_hz_;
  TipProvider tip_provider_;
  std::int64_t last_taken_ns_ = 0;
  bool taken_any_ = false;
};

}  // namespace lapsurgie::ui::calibration
