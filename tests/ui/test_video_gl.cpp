// The OpenGL view on a real GL context (Mesa under Xvfb: `gui.video_gl` runs
// this under xvfb-run with QT_QPA_PLATFORM=xcb): I420 frames converted on the
// GPU, each eye exactly in its side-by-side rectangle, the frame presented
// after the swap, the HUD blended identically in both eyes at its disparity,
// and the FROZEN warning over the last image. The images are grabbed from the
// screen (the view draws in a native child window of its own). Skipped where
// there is no OpenGL, unless LAPSURGIE_REQUIRE_GL is set (then it fails).
#include <QDir>
#include <QScreen>
#include <QtTest>
#include <cstdlib>

#include "gui_test_registry.hpp"
#include "lapsurgie/ui/video/hmd_window.hpp"
#include "lapsurgie/ui/video/stereo_view.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "test_video_frames.hpp"

namespace {

using lapsurgie::gui_test::EyePattern;
using lapsurgie::gui_test::ManualClocks;
using lapsurgie::ui::video::HmdWindow;
using lapsurgie::ui::video::VideoFeed;
using lapsurgie::ui::video::ViewBackend;
using lapsurgie::video::SbsMode;

constexpr int kEyeWidth = 1280;
constexpr int kEyeHeight = 720;
const EyePattern kLeft{QColor(180, 60, 40), QColor(235, 235, 235), 64};
const EyePattern kRight{QColor(40, 80, 170), QColor(230, 210, 30), 64};
constexpr int kTolerance = 3;  // 8-bit YUV → RGB rounding

bool near(const QColor& seen, const QColor& expected) {
  return std::abs(seen.red() - expected.red()) <= kTolerance && std::abs(seen.green() - expected.green()) <= kTolerance &&
         std::abs(seen.blue() - expected.blue()) <= kTolerance;
}

QString describe(const QColor& seen, const QColor& expected, int x, int y) {
  return QStringLiteral("(%1, %2): saw %3, expected %4").arg(x).arg(y).arg(seen.name(), expected.name());
}

#define CHECK_COLOUR(image, x, y, expected)                                           \
  do {                                                                                \
    const QColor seen_ = (image).pixelColor((x), (y));                                \
    QVERIFY2(near(seen_, (expected)), qPrintable(describe(seen_, (expected), (x), (y)))); \
  } while (false)

/// What the X server shows in the window, its child windows included.
QImage on_screen(QWidget& window) {
  return window.screen()->grabWindow(window.winId()).toImage().convertToFormat(QImage::Format_RGB32);
}

int count_near(const QImage& image, const QRect& area, const QColor& colour) {
  int count = 0;
  for (int y = area.top(); y <= area.bottom(); ++y) {
    for (int x = area.left(); x <= area.right(); ++x) count += near(image.pixelColor(x, y), colour) ? 1 : 0;
  }
  return count;
}

QRect qrect(const lapsurgie::video::PixelRect& rect) { return {rect.x, rect.y, rect.width, rect.height}; }

}  // namespace

class VideoGlTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    if (!lapsurgie::ui::video::opengl_available()) {
      if (qEnvironmentVariableIsSet("LAPSURGIE_REQUIRE_GL")) QFAIL("no OpenGL context on this display");
      QSKIP("no OpenGL on this platform");
    }
    QCOMPARE(lapsurgie::ui::video::preferred_view_backend(), ViewBackend::opengl);
  }

  void i420_eyes_in_their_rects_data() {
    QTest::addColumn<int>("mode_index");
    QTest::newRow("full") << static_cast<int>(SbsMode::full);
    QTest::newRow("half") << static_cast<int>(SbsMode::half);
  }

  void i420_eyes_in_their_rects() {
    QFETCH(int, mode_index);
    const auto mode = static_cast<SbsMode>(mode_index);
    ManualClocks time;
    VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
    HmdWindow window{feed, ViewBackend::opengl};
    window.setSbsMode(mode);
    window.setHudInformationVisible(false);
    window.resize(1920, 1080);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    feed.deliver(lapsurgie::gui_test::i420_frame(kEyeWidth, kEyeHeight, kLeft, kRight, 1));
    QTRY_COMPARE(feed.summary().presented, 1u);  // after the swap
    QVERIFY(window.view()->problem().isEmpty());

    const QImage image = on_screen(window);
    QCOMPARE(image.size(), QSize(1920, 1080));
    QVERIFY(image.save(QDir(lapsurgie::gui_test::artifacts_dir())
                           .filePath(QStringLiteral("hmd_gl_%1.png").arg(QString::fromLatin1(to_string(mode).data())))));
    const auto layout = lapsurgie::video::sbs_layout(mode, kEyeWidth, kEyeHeight, 1920, 1080);
    for (int eye = 0; eye < 2; ++eye) {
      const auto& r = eye == 0 ? layout.left : layout.right;
      const EyePattern& pattern = eye == 0 ? kLeft : kRight;
      const int cy = r.y + r.height / 2;
      const int cx = r.x + r.width / 2;
      CHECK_COLOUR(image, r.x, cy, pattern.grid);
      CHECK_COLOUR(image, r.x + r.width - 1, cy, pattern.grid);
      CHECK_COLOUR(image, cx, r.y, pattern.grid);
      CHECK_COLOUR(image, cx, r.y + r.height - 1, pattern.grid);
      if (r.y > 0) CHECK_COLOUR(image, cx, r.y - 1, QColor(Qt::black));
      if (r.y + r.height < 1080) CHECK_COLOUR(image, cx, r.y + r.height, QColor(Qt::black));
      if (eye == 0 && r.x > 0) CHECK_COLOUR(image, r.x - 1, cy, QColor(Qt::black));
      // A grid cell's middle (source pixel 96, 96): the fill, converted on the GPU.
      const int fx = r.x + static_cast<int>(96.5 * r.width / kEyeWidth);
      const int fy = r.y + static_cast<int>(96.5 * r.height / kEyeHeight);
      CHECK_COLOUR(image, fx, fy, pattern.fill);
    }
  }

  void hud_in_both_eyes_and_frozen_warning() {
    ManualClocks time;
    VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
    HmdWindow window{feed, ViewBackend::opengl};
    window.setSbsMode(SbsMode::full);
    window.setHudDisparity(24);
    lapsurgie::ui::video::HudState hud;
    hud.arms[0].state = lapsurgie::teleop::ArmState::engaged;
    hud.arms[1].state = lapsurgie::teleop::ArmState::clutched;
    hud.faults << QStringLiteral("left: master sample 32 ms old (limit 20 ms): holding");
    window.setHudState(hud);
    window.resize(1920, 1080);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Both eyes the same plain image, so that only the HUD differs.
    const EyePattern plain{QColor(90, 90, 90), QColor(90, 90, 90), 1 << 20};
    auto frame = lapsurgie::gui_test::i420_frame(kEyeWidth, kEyeHeight, plain, plain, 1);
    frame.stamp = lapsurgie::video::FrameStamp{time.realtime_ns - 45'000'000, 1};
    feed.deliver(frame);
    QTRY_COMPARE(feed.summary().presented, 1u);
    QVERIFY(!window.warning());

    const auto layout = lapsurgie::video::sbs_layout(SbsMode::full, kEyeWidth, kEyeHeight, 1920, 1080);
    const auto disparity = lapsurgie::video::hud_disparity(SbsMode::full, 24);
    const QColor engaged = lapsurgie::ui::arm_state_background(lapsurgie::teleop::ArmState::engaged);
    QImage image;
    // The HUD is drawn at the next turn of the event loop after the frame.
    QTRY_VERIFY((image = on_screen(window), count_near(image, qrect(layout.left), engaged) > 500));
    QVERIFY(image.save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("hmd_gl_hud.png"))));
    const int inset = 16;
    int hud_pixels = 0;
    int mismatches = 0;
    for (int y = layout.left.y; y < layout.left.y + layout.left.height; ++y) {
      for (int h = inset; h < layout.left.width - inset; ++h) {
        const QRgb left = image.pixel(layout.left.x + disparity.left_dx + h, y);
        hud_pixels += near(QColor(left), plain.fill) ? 0 : 1;
        mismatches += left != image.pixel(layout.right.x + disparity.right_dx + h, y) ? 1 : 0;
      }
    }
    QVERIFY2(hud_pixels > 5000, qPrintable(QStringLiteral("HUD pixels: %1").arg(hud_pixels)));
    QCOMPARE(mismatches, 0);

    // No new frame for longer than the freeze threshold: FROZEN, in both eyes.
    time.advance(0.5);
    QTRY_VERIFY(window.warning() && window.warning()->title == QStringLiteral("FROZEN"));
    const QColor warning_red(200, 0, 0);
    const int big = layout.left.width * layout.left.height / 20;
    QTRY_VERIFY((image = on_screen(window), count_near(image, qrect(layout.left), warning_red) > big));
    QVERIFY(image.save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("hmd_gl_frozen.png"))));
    QCOMPARE(count_near(image, qrect(layout.left), warning_red), count_near(image, qrect(layout.right), warning_red));
  }
};

LAPSURGIE_GUI_TEST(VideoGlTest)
#include "test_video_gl.moc"
