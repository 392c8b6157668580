// The video feed's hand-over (coalescing, events, each frame presented
// once across views) and the preview panel's statistics line and HMD button,
// offscreen with the raster view.
#include <QDir>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/ui/video/hmd_window.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "lapsurgie/ui/video/video_preview.hpp"
#include "test_video_frames.hpp"

namespace {

using lapsurgie::devices::video::SourceEvent;
using lapsurgie::devices::video::SourceEventKind;
using lapsurgie::gui_test::EyePattern;
using lapsurgie::gui_test::ManualClocks;
using lapsurgie::ui::video::FeedState;
using lapsurgie::ui::video::VideoFeed;
using lapsurgie::ui::video::VideoPreview;
using lapsurgie::ui::video::ViewBackend;

const EyePattern kLeft{QColor(200, 120, 40), QColor(255, 255, 255), 32};
const EyePattern kRight{QColor(40, 120, 200), QColor(255, 255, 0), 32};

/// Frames presented, as of now (the summary is otherwise refreshed at 4 Hz).
std::uint64_t presented_now(VideoFeed& feed) {
  feed.refreshSummary();
  return feed.summary().presented;
}

lapsurgie::devices::video::StereoFrame frame_number(ManualClocks& time, std::uint32_t index) {
  auto frame = lapsurgie::gui_test::bgrx_frame(320, 180, kLeft, kRight, index);
  frame.stamp = lapsurgie::video::FrameStamp{time.realtime_ns - 30'000'000, index};
  frame.first_packet_steady_ns = time.steady_ns - 5'000'000;
  return frame;
}

}  // namespace

class VideoPreviewTest : public QObject {
  Q_OBJECT

 private slots:
  void stats_line_counts_received_and_presented() {
    ManualClocks time;
    VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
    feed.setSourceLabel(QStringLiteral("test frames"));
    VideoPreview preview{feed, ViewBackend::raster};
    preview.resize(960, 560);
    preview.show();
    QVERIFY(QTest::qWaitForWindowExposed(&preview));
    QVERIFY(preview.sourceText().contains(QStringLiteral("test frames")));
    QVERIFY(preview.statsText().contains(QStringLiteral("received 0 · presented 0 · dropped 0")));

    for (std::uint32_t index = 1; index <= 5; ++index) {
      time.advance(1.0 / 60.0);
      feed.deliver(frame_number(time, index));
      QTRY_COMPARE(presented_now(feed), static_cast<std::uint64_t>(index));
    }
    QTRY_VERIFY2(preview.statsText().contains(QStringLiteral("received 5 · presented 5 · dropped 0")),
                 qPrintable(preview.statsText()));
    QVERIFY(preview.statsText().contains(QStringLiteral("glass-to-glass p50 30.0 / p99 30.0 ms")));
    QVERIFY2(preview.statsText().contains(QStringLiteral("console-added p50 5.0 / p99 5.0 ms")),
             qPrintable(preview.statsText()));

    // Three frames before the GUI thread takes any: one is shown, two are dropped.
    for (std::uint32_t index = 6; index <= 8; ++index) feed.deliver(frame_number(time, index));
    QTRY_COMPARE(presented_now(feed), 6u);
    QTRY_VERIFY2(preview.statsText().contains(QStringLiteral("received 8 · presented 6 · dropped 2")),
                 qPrintable(preview.statsText()));
    QCOMPARE(preview.view()->frame()->sequence, 8u);  // the newest

    // The source's events, with their message.
    feed.deliverEvent(SourceEvent{SourceEventKind::lost, time.steady_ns, "v4l2src0: device /dev/video0 is gone"});
    QTRY_COMPARE(feed.state(), FeedState::lost);
    QTRY_VERIFY(preview.statusText().startsWith(QStringLiteral("lost: v4l2src0: device /dev/video0 is gone")));
    QVERIFY(QDir(lapsurgie::gui_test::artifacts_dir()).exists());
    QVERIFY(preview.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("video_preview.png"))));
    feed.deliverEvent(SourceEvent{SourceEventKind::streaming, time.steady_ns, "frames again"});
    QTRY_COMPARE(feed.state(), FeedState::streaming);
    QTRY_VERIFY(preview.statusText().startsWith(QStringLiteral("streaming")));
  }

  void hmd_button_asks_and_follows_the_window() {
    VideoFeed feed;
    VideoPreview preview{feed, ViewBackend::raster};
    QSignalSpy requested(&preview, &VideoPreview::hmdWindowRequested);
    preview.hmdButton()->click();
    QCOMPARE(requested.count(), 1);
    QCOMPARE(requested.at(0).at(0).toBool(), true);
    preview.setHmdWindowOpen(false);  // the window closed itself: no request
    QCOMPARE(requested.count(), 1);
    QVERIFY(!preview.hmdButton()->isChecked());
    preview.hmdButton()->click();
    QCOMPARE(requested.at(1).at(0).toBool(), true);
    preview.hmdButton()->click();
    QCOMPARE(requested.at(2).at(0).toBool(), false);
  }

  void each_frame_presented_once_across_views() {
    ManualClocks time;
    VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
    VideoPreview preview{feed, ViewBackend::raster};
    lapsurgie::ui::video::HmdWindow hmd{feed, ViewBackend::raster};
    preview.resize(640, 400);
    hmd.resize(1920, 1080);
    preview.show();
    hmd.show();
    QVERIFY(QTest::qWaitForWindowExposed(&hmd));
    for (std::uint32_t index = 1; index <= 4; ++index) {
      time.advance(1.0 / 60.0);
      feed.deliver(frame_number(time, index));
      QTRY_COMPARE(hmd.view()->frame()->sequence, static_cast<std::uint64_t>(index));
      QTRY_COMPARE(preview.view()->frame()->sequence, static_cast<std::uint64_t>(index));
      QTRY_COMPARE(presented_now(feed), static_cast<std::uint64_t>(index));
      hmd.view()->repaint();  // a repaint of a frame already shown is no new presentation
      preview.view()->repaint();
    }
    feed.refreshSummary();
    QCOMPARE(feed.summary().presented, 4u);
    QCOMPARE(feed.summary().repeated, 0u);
    QVERIFY(!feed.summary().frozen);
  }

  void raster_view_refuses_i420_with_a_message() {
    ManualClocks time;
    VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
    VideoPreview preview{feed, ViewBackend::raster};
    preview.resize(640, 400);
    preview.show();
    QVERIFY(QTest::qWaitForWindowExposed(&preview));
    feed.deliver(lapsurgie::gui_test::i420_frame(320, 180, kLeft, kRight, 1));
    QTRY_VERIFY(preview.view()->frame().has_value());
    QVERIFY(preview.view()->problem().contains(QStringLiteral("BGRx")));
    QTRY_VERIFY(preview.statusText().contains(QStringLiteral("no OpenGL")));
    preview.view()->repaint();
    feed.refreshSummary();
    QCOMPARE(feed.summary().presented, 0u);  // nothing reached the screen
    QCOMPARE(feed.summary().received, 1u);
  }
};

LAPSURGIE_GUI_TEST(VideoPreviewTest)
#include "test_video_preview.moc"
