// The HMD window under offscreen (raster view): each eye exactly in its
// side-by-side rectangle in full and half mode, the HUD identical in both
// eyes at ± its disparity, and the FROZEN / NO VIDEO warning following the
// frames (time driven by hand through the feed's clocks).
#include <QDir>
#include <QGuiApplication>
#include <QScreen>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/ui/video/hmd_window.hpp"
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
const EyePattern kLeft{QColor(40, 160, 60), QColor(250, 250, 250), 64};
const EyePattern kRight{QColor(40, 60, 170), QColor(250, 230, 0), 64};
const QColor kWarningRed(200, 0, 0);

QRgb rgb(const QImage& image, int x, int y) { return image.pixel(x, y) & 0xffffffU; }
QRgb rgb(const QColor& colour) { return colour.rgb() & 0xffffffU; }

QRect qrect(const lapsurgie::video::PixelRect& rect) { return {rect.x, rect.y, rect.width, rect.height}; }

/// The expected colour just outside `eye` at (x, y): the other eye's border or black.
QRgb outside(const QRect& other_eye, const EyePattern& other, int x, int y) {
  return other_eye.contains(x, y) ? rgb(other.grid) : rgb(QColor(Qt::black));
}

void check_eye(const QImage& image, const QRect& eye, const EyePattern& pattern, const QRect& other_eye,
               const EyePattern& other) {
  const int cx = eye.x() + eye.width() / 2;
  const int cy = eye.y() + eye.height() / 2;
  // Inside every edge: the 2-px border. Just outside: black (or the other eye).
  QCOMPARE(rgb(image, eye.left(), cy), rgb(pattern.grid));
  QCOMPARE(rgb(image, eye.right(), cy), rgb(pattern.grid));
  QCOMPARE(rgb(image, cx, eye.top()), rgb(pattern.grid));
  QCOMPARE(rgb(image, cx, eye.bottom()), rgb(pattern.grid));
  if (eye.left() > 0) QCOMPARE(rgb(image, eye.left() - 1, cy), outside(other_eye, other, eye.left() - 1, cy));
  if (eye.right() + 1 < image.width()) {
    QCOMPARE(rgb(image, eye.right() + 1, cy), outside(other_eye, other, eye.right() + 1, cy));
  }
  if (eye.top() > 0) QCOMPARE(rgb(image, cx, eye.top() - 1), rgb(QColor(Qt::black)));
  if (eye.bottom() + 1 < image.height()) QCOMPARE(rgb(image, cx, eye.bottom() + 1), rgb(QColor(Qt::black)));
  // Inside a grid cell (source pixel 96, 96): the fill.
  const int fx = eye.x() + static_cast<int>((96.5 * eye.width()) / kEyeWidth);
  const int fy = eye.y() + static_cast<int>((96.5 * eye.height()) / kEyeHeight);
  QCOMPARE(rgb(image, fx, fy), rgb(pattern.fill));
}

int count_colour(const QImage& image, const QRect& area, const QColor& colour) {
  int count = 0;
  for (int y = area.top(); y <= area.bottom(); ++y) {
    for (int x = area.left(); x <= area.right(); ++x) count += rgb(image, x, y) == rgb(colour) ? 1 : 0;
  }
  return count;
}

void save(const QImage& image, const QString& name) {
  QVERIFY(image.save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(name)));
}

/// A shown window of `width` × 1080 in `mode`, with the frame on screen.
struct Rig {
  ManualClocks time;
  VideoFeed feed{nullptr, VideoFeed::kDefaultFreezeAfter, time.clocks()};
  HmdWindow window{feed, ViewBackend::raster};

  Rig(SbsMode mode, int width) {
    window.setSbsMode(mode);
    window.resize(width, 1080);
    window.show();
  }
};

}  // namespace

class HmdWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void each_eye_in_its_rect_data() {
    QTest::addColumn<int>("mode_index");
    QTest::addColumn<int>("width");
    QTest::newRow("full 3840") << static_cast<int>(SbsMode::full) << 3840;
    QTest::newRow("full 1920 letterboxed") << static_cast<int>(SbsMode::full) << 1920;
    QTest::newRow("half 1920") << static_cast<int>(SbsMode::half) << 1920;
  }

  void each_eye_in_its_rect() {
    QFETCH(int, mode_index);
    const auto mode = static_cast<SbsMode>(mode_index);
    QFETCH(int, width);
    Rig rig(mode, width);
    rig.window.setHudInformationVisible(false);  // only the video (the image is live: no warning)
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    rig.feed.deliver(lapsurgie::gui_test::bgrx_frame(kEyeWidth, kEyeHeight, kLeft, kRight));
    QTRY_VERIFY(rig.window.view()->frame().has_value());
    QTRY_COMPARE(rig.feed.summary().presented, 1u);
    QVERIFY(!rig.window.warning());

    const QImage image = rig.window.grab().toImage();
    QCOMPARE(image.size(), QSize(width, 1080));
    const auto layout = lapsurgie::video::sbs_layout(mode, kEyeWidth, kEyeHeight, width, 1080);
    QCOMPARE(layout.right.x, layout.left.x + width / 2);
    check_eye(image, qrect(layout.left), kLeft, qrect(layout.right), kRight);
    check_eye(image, qrect(layout.right), kRight, qrect(layout.left), kLeft);
    save(image, QStringLiteral("hmd_%1_%2.png").arg(QString::fromLatin1(to_string(mode).data())).arg(width));
  }

  void hud_identical_in_both_eyes_at_the_disparity_data() {
    QTest::addColumn<int>("mode_index");
    QTest::addColumn<int>("width");
    QTest::newRow("full") << static_cast<int>(SbsMode::full) << 3840;
    QTest::newRow("half") << static_cast<int>(SbsMode::half) << 1920;
  }

  void hud_identical_in_both_eyes_at_the_disparity() {
    QFETCH(int, mode_index);
    const auto mode = static_cast<SbsMode>(mode_index);
    QFETCH(int, width);
    Rig rig(mode, width);
    rig.window.setHudDisparity(24);
    lapsurgie::ui::video::HudState hud;
    hud.arms[0].state = lapsurgie::teleop::ArmState::engaged;
    hud.arms[0].theta_level = lapsurgie::ui::ThetaLevel::limit;
    hud.arms[0].theta_index = 2;
    hud.arms[0].theta_deg = -45.0;
    hud.arms[1].state = lapsurgie::teleop::ArmState::clutched;
    hud.arms[1].theta_level = lapsurgie::ui::ThetaLevel::warning;
    hud.arms[1].theta_deg = 41.2;
    hud.faults << QStringLiteral("left: master sample 32 ms old (limit 20 ms): holding");
    rig.window.setHudState(hud);
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    // Both eyes the same plain image (border only), so that only the HUD differs.
    const EyePattern plain{QColor(90, 90, 90), QColor(90, 90, 90), 1 << 20};
    auto frame = lapsurgie::gui_test::bgrx_frame(kEyeWidth, kEyeHeight, plain, plain);
    frame.stamp = lapsurgie::video::FrameStamp{rig.time.realtime_ns - 45'000'000, 7};
    rig.feed.deliver(frame);
    QTRY_COMPARE(rig.feed.summary().presented, 1u);
    rig.feed.refreshSummary();

    const QImage image = rig.window.grab().toImage();
    save(image, QStringLiteral("hmd_hud_%1.png").arg(QString::fromLatin1(to_string(mode).data())));
    const auto layout = lapsurgie::video::sbs_layout(mode, kEyeWidth, kEyeHeight, width, 1080);
    const auto disparity = lapsurgie::video::hud_disparity(mode, 24);
    QVERIFY(disparity.left_dx > 0);
    QCOMPARE(disparity.right_dx, -disparity.left_dx);
    const int left_origin = layout.left.x + disparity.left_dx;
    const int right_origin = layout.right.x + disparity.right_dx;
    const int inset = 16;  // clear of the eyes' edges and the shift
    int hud_pixels = 0;
    int mismatches = 0;
    for (int y = layout.left.y; y < layout.left.y + layout.left.height; ++y) {
      for (int h = inset; h < layout.left.width - inset; ++h) {
        const QRgb left = rgb(image, left_origin + h, y);
        const QRgb right = rgb(image, right_origin + h, y);
        hud_pixels += left != rgb(plain.fill) ? 1 : 0;
        mismatches += left != right ? 1 : 0;
      }
    }
    QVERIFY2(hud_pixels > 5000, qPrintable(QStringLiteral("HUD pixels: %1").arg(hud_pixels)));
    QCOMPARE(mismatches, 0);
    // Without the disparity the two eyes would not match: the check can fail.
    int unshifted_mismatches = 0;
    for (int y = layout.left.y; y < layout.left.y + layout.left.height; ++y) {
      for (int h = inset; h < layout.left.width - inset; ++h) {
        unshifted_mismatches += rgb(image, layout.left.x + h, y) != rgb(image, layout.right.x + h, y) ? 1 : 0;
      }
    }
    QVERIFY(unshifted_mismatches > 100);
    // The left arm's state band is on screen in its colour.
    QVERIFY(count_colour(image, qrect(layout.left),
                         lapsurgie::ui::arm_state_background(lapsurgie::teleop::ArmState::engaged)) > 500);
    QVERIFY(!rig.window.warning());
  }

  void frozen_warning_follows_the_frames() {
    Rig rig(SbsMode::full, 1920);
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    const auto layout = lapsurgie::video::sbs_layout(SbsMode::full, kEyeWidth, kEyeHeight, 1920, 1080);
    const QRect left = qrect(layout.left);
    const QRect right = qrect(layout.right);
    const int big = left.width() * left.height() / 20;

    // Before any frame: NO VIDEO, large, in both eyes.
    QVERIFY(rig.window.warning());
    QCOMPARE(rig.window.warning()->title, QStringLiteral("NO VIDEO"));
    QImage image = rig.window.grab().toImage();
    save(image, QStringLiteral("hmd_no_video.png"));
    QVERIFY(count_colour(image, left, kWarningRed) > big);
    QCOMPARE(count_colour(image, left, kWarningRed), count_colour(image, right, kWarningRed));

    auto deliver = [&](std::uint64_t sequence) {
      auto frame = lapsurgie::gui_test::bgrx_frame(kEyeWidth, kEyeHeight, kLeft, kRight, sequence);
      frame.stamp = lapsurgie::video::FrameStamp{rig.time.realtime_ns - 40'000'000, static_cast<std::uint32_t>(sequence)};
      rig.feed.deliver(frame);
    };
    deliver(1);
    QTRY_VERIFY(!rig.window.warning());
    image = rig.window.grab().toImage();
    QCOMPARE(count_colour(image, left, kWarningRed), 0);

    // No new frame for longer than the freeze threshold: FROZEN over the last image.
    rig.time.advance(0.5);
    QTRY_VERIFY(rig.window.warning() && rig.window.warning()->title == QStringLiteral("FROZEN"));
    QVERIFY(rig.window.warning()->detail.contains(QStringLiteral("0.5 s")));
    image = rig.window.grab().toImage();
    save(image, QStringLiteral("hmd_frozen.png"));
    QVERIFY(count_colour(image, left, kWarningRed) > big);
    QCOMPARE(count_colour(image, left, kWarningRed), count_colour(image, right, kWarningRed));
    QCOMPARE(rgb(image, left.left(), left.center().y()), rgb(kLeft.grid));  // the last image stays under it

    // Frames again: the warning goes.
    rig.time.advance(0.016);
    deliver(2);
    QTRY_VERIFY(!rig.window.warning());
    image = rig.window.grab().toImage();
    QCOMPARE(count_colour(image, left, kWarningRed), 0);
    QCOMPARE(count_colour(image, right, kWarningRed), 0);
  }

  void screen_choice_falls_back_to_the_primary_screen() {
    QScreen* primary = QGuiApplication::primaryScreen();
    QVERIFY(primary);
    if (!primary->name().isEmpty()) {  // the offscreen platform's screen has no name
      const auto named = lapsurgie::ui::video::choose_screen(primary->name());
      QCOMPARE(named.screen, primary);
      QVERIFY(named.note.isEmpty());
    }
    const auto missing = lapsurgie::ui::video::choose_screen(QStringLiteral("HDMI-9-absent"));
    QCOMPARE(missing.screen, primary);
    QVERIFY(missing.note.contains(QStringLiteral("HDMI-9-absent")));
    QVERIFY(missing.note.contains(QStringLiteral("primary")));
    QVERIFY(!lapsurgie::ui::video::choose_screen({}).note.isEmpty());
  }
};

LAPSURGIE_GUI_TEST(HmdWindowTest)
#include "test_video_hmd.moc"
