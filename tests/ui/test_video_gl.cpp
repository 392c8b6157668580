// The OpenGL view on a real GL context (Mesa under Xvfb: `gui.video_gl` runs
// this under xvfb-run with QT_QPA_PLATFORM=xcb): I420 frames converted on the
// GPU, each eye exactly in its side-by-side rectangle, the frame presented
// after the swap. Skipped where there is no OpenGL, unless
// LAPSURGIE_REQUIRE_GL is set (then it fails).
#include <QDir>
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

    const QImage image = window.grab().toImage();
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
};

LAPSURGIE_GUI_TEST(VideoGlTest)
#include "test_video_gl.moc"
