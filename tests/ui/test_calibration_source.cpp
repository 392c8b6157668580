// The wizards' frames from the video feed: the left eye as grey (the Y plane
// of I420, BGRx converted), at most max_rate_hz, with the tip pose of the moment.
#include <QSignalSpy>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/ui/calibration/video_feed_frame_source.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "test_video_frames.hpp"

namespace {

using lapsurgie::gui_test::EyePattern;
using lapsurgie::gui_test::ManualClocks;
using lapsurgie::ui::calibration::CalibrationFramePtr;
using lapsurgie::ui::calibration::CalibrationFrameSource;
using lapsurgie::ui::calibration::TipSample;
using lapsurgie::ui::calibration::VideoFeedFrameSource;
using lapsurgie::ui::video::VideoFeed;

const EyePattern kLeft{QColor(100, 100, 100), QColor(250, 250, 250), 16};
const EyePattern kRight{QColor(20, 20, 20), QColor(0, 0, 0), 16};

std::uint8_t pixel(const CalibrationFramePtr& frame, int x, int y) {
  return frame->gray.pixels.at(static_cast<std::size_t>(y) * static_cast<std::size_t>(frame->gray.width) +
                               static_cast<std::size_t>(x));
}

}  // namespace

class CalibrationSourceTest : public QObject {
  Q_OBJECT

 private slots:
  void takes_the_left_eye_as_grey_at_most_ten_times_a_second() {
    ManualClocks time;
    VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
    VideoFeedFrameSource source{feed, 10.0};
    int tips_asked = 0;
    source.setTipProvider([&] {
      ++tips_asked;
      return TipSample{Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.3)), true};
    });
    QSignalSpy frames(&source, &CalibrationFrameSource::frameArrived);

    auto deliver = [&](lapsurgie::devices::video::StereoFrame frame, std::int64_t at_ns) {
      frame.delivered_steady_ns = at_ns;
      feed.deliver(frame);
      QCoreApplication::processEvents();
    };
    deliver(lapsurgie::gui_test::bgrx_frame(64, 48, kLeft, kRight, 0), 1'000'000'000);
    QTRY_COMPARE(frames.count(), 1);
    const CalibrationFramePtr bgrx = source.latest();
    QCOMPARE(bgrx->gray.width, 64);
    QCOMPARE(bgrx->gray.height, 48);
    QCOMPARE(int(pixel(bgrx, 5, 5)), 100);   // the left eye's fill, not the right's
    QCOMPARE(int(pixel(bgrx, 0, 0)), 250);   // its border
    QCOMPARE(bgrx->display.size(), QSize(64, 48));
    QCOMPARE(bgrx->steady_ns, std::int64_t{1'000'000'000});
    QVERIFY(bgrx->tip.base_T_tip.has_value());
    QVERIFY(bgrx->tip.still);
    QCOMPARE(bgrx->tip.base_T_tip->translation().z(), 0.3);

    // 50 ms later: too soon for 10 Hz, dropped; 100 ms after the first: taken.
    deliver(lapsurgie::gui_test::i420_frame(64, 48, kLeft, kRight, 1), 1'050'000'000);
    deliver(lapsurgie::gui_test::i420_frame(64, 48, kLeft, kRight, 2), 1'100'000'000);
    QTRY_COMPARE(frames.count(), 2);
    QCOMPARE(tips_asked, 2);
    const CalibrationFramePtr i420 = source.latest();
    QCOMPARE(i420->steady_ns, std::int64_t{1'100'000'000});
    QCOMPARE(int(pixel(i420, 5, 5)), int(lapsurgie::gui_test::to_yuv(kLeft.fill).y));
    QCOMPARE(int(pixel(i420, 63, 47)), int(lapsurgie::gui_test::to_yuv(kLeft.grid).y));
  }

  void ignores_empty_frames() {
    CalibrationFrameSource source;
    QSignalSpy frames(&source, &CalibrationFrameSource::frameArrived);
    source.push(nullptr);
    source.push(std::make_shared<lapsurgie::ui::calibration::CalibrationFrame>());
    QCOMPARE(frames.count(), 0);
    QVERIFY(source.latest() == nullptr);
  }
};

LAPSURGIE_GUI_TEST(CalibrationSourceTest)
#include "test_calibration_source.moc"
