// The HMD window under offscreen (raster view): each eye exactly in its
// side-by-side rectangle in full and half mode, the HUD identical in both
// eyes at ± its disparity, a crowded HUD fitting its eyes at full SBS
// 3840×1080 and half SBS 1920×1080 (layout and pixels), and the FROZEN / NO
// VIDEO warning following the frames (time driven by hand through the
// feed's clocks).
#include <QDir>
#include <QGuiApplication>
#include <QScreen>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "hud_layout_checks.hpp"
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

/// Within `tolerance` (sum of the channels' differences): antialiased edges differ.
bool near(QRgb pixel, const QColor& colour, int tolerance = 60) {
  return std::abs(qRed(pixel) - colour.red()) + std::abs(qGreen(pixel) - colour.green()) +
             std::abs(qBlue(pixel) - colour.blue()) <
         tolerance;
}

int count_near(const QImage& image, const QRect& area, const QColor& colour) {
  int count = 0;
  const QRect inside = area & image.rect();
  for (int y = inside.top(); y <= inside.bottom(); ++y) {
    for (int x = inside.left(); x <= inside.right(); ++x) count += near(image.pixel(x, y), colour) ? 1 : 0;
  }
  return count;
}

struct EyeComparison {
  int hud_pixels = 0;  ///< left-eye pixels that are not the plain picture
  int mismatches = 0;  ///< pixels where the eyes differ
};
/// The left eye shifted by left_dx against the right by right_dx, away from the eyes' edges.
EyeComparison compare_eyes(const QImage& image, const lapsurgie::video::SbsLayout& layout, int left_dx, int right_dx,
                           const QColor& plain) {
  const int left_origin = layout.left.x + left_dx;
  const int right_origin = layout.right.x + right_dx;
  const int inset = 16;  // clear of the eyes' edges and the shift
  EyeComparison out;
  for (int y = layout.left.y; y < layout.left.y + layout.left.height; ++y) {
    for (int h = inset; h < layout.left.width - inset; ++h) {
      const QRgb left = rgb(image, left_origin + h, y);
      out.hud_pixels += left != rgb(plain) ? 1 : 0;
      out.mismatches += left != rgb(image, right_origin + h, y) ? 1 : 0;
    }
  }
  return out;
}

/// The HMD's two sizes: full SBS 3840×1080, half SBS 1920×1080.
void sizes_data() {
  QTest::addColumn<int>("mode_index");
  QTest::addColumn<int>("width");
  QTest::newRow("full 3840x1080") << static_cast<int>(SbsMode::full) << 3840;
  QTest::newRow("half 1920x1080") << static_cast<int>(SbsMode::half) << 1920;
}

void save(const QImage& image, const QString& name) {
  QVERIFY(image.save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(name)));
}

/// A shown window of `width` × 1080 in `mode`, with the frame on screen.
// Both eyes the same plain image (border only), so that only the HUD differs.
const EyePattern kPlainEye{QColor(90, 90, 90), QColor(90, 90, 90), 1 << 20};

struct Rig {
  /// kPlainEye in both eyes, stamped 45 ms before now.
  void deliver_plain_frame() {
    auto frame = lapsurgie::gui_test::bgrx_frame(kEyeWidth, kEyeHeight, kPlainEye, kPlainEye);
    frame.stamp = lapsurgie::video::FrameStamp{time.realtime_ns - 45'000'000, 7};
    feed.deliver(frame);
  }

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
    rig.deliver_plain_frame();
    QTRY_COMPARE(rig.feed.summary().presented, 1u);
    rig.feed.refreshSummary();

    const QImage image = rig.window.grab().toImage();
    save(image, QStringLiteral("hmd_hud_%1.png").arg(QString::fromLatin1(to_string(mode).data())));
    const auto layout = lapsurgie::video::sbs_layout(mode, kEyeWidth, kEyeHeight, width, 1080);
    const auto disparity = lapsurgie::video::hud_disparity(mode, 24);
    QVERIFY(disparity.left_dx > 0);
    QCOMPARE(disparity.right_dx, -disparity.left_dx);
    const EyeComparison eyes = compare_eyes(image, layout, disparity.left_dx, disparity.right_dx, kPlainEye.fill);
    QVERIFY2(eyes.hud_pixels > 5000, qPrintable(QStringLiteral("HUD pixels: %1").arg(eyes.hud_pixels)));
    QCOMPARE(eyes.mismatches, 0);
    // Without the disparity the two eyes would not match: the check can fail.
    QVERIFY(compare_eyes(image, layout, 0, 0, kPlainEye.fill).mismatches > 100);
    // The left arm's state band is on screen in its colour.
    QVERIFY(count_colour(image, qrect(layout.left),
                         lapsurgie::ui::arm_state_background(lapsurgie::teleop::ArmState::engaged)) > 500);
    QVERIFY(!rig.window.warning());
  }

  void crowded_hud_layout_fits_its_eyes_data() { sizes_data(); }

  // The layout alone: every text inside its eye after the shift, none
  // overlapping, none wider than its band, clear of the warning box and of
  // the timestamp strip (32 rows of 720 → 48 px), each read whole.
  void crowded_hud_layout_fits_its_eyes() {
    QFETCH(int, mode_index);
    const auto mode = static_cast<SbsMode>(mode_index);
    QFETCH(int, width);
    const auto sbs = lapsurgie::video::sbs_layout(mode, kEyeWidth, kEyeHeight, width, 1080);
    const auto state = lapsurgie::gui_test::crowded_hud_state();
    const auto video = lapsurgie::gui_test::crowded_video();
    const auto eyes = lapsurgie::ui::video::hud_layouts(sbs, mode, 24, state, video, QFont());
    const double squeeze = mode == SbsMode::half ? 0.5 : 1.0;
    const int strip_rows = 32 * 1080 / kEyeHeight;
    for (const auto& eye : eyes) {
      const QStringList findings = lapsurgie::gui_test::hud_findings(eye, strip_rows);
      QVERIFY2(findings.isEmpty(), qPrintable(findings.join(QLatin1Char('\n'))));
      lapsurgie::gui_test::check_crowded_texts(eye, state, video, squeeze);
      if (QTest::currentTestFailed()) return;
    }
    // The right eye is the left one moved by the eyes' offset and the disparity.
    const auto disparity = lapsurgie::video::hud_disparity(mode, 24);
    const int shift = sbs.right.x - sbs.left.x + disparity.right_dx - disparity.left_dx;
    QCOMPARE(eyes[1].items.size(), eyes[0].items.size());
    for (qsizetype i = 0; i < eyes[0].items.size(); ++i) {
      QCOMPARE(eyes[1].items[i].rect, eyes[0].items[i].rect.translated(shift, 0));
      QCOMPARE(eyes[1].items[i].text, eyes[0].items[i].text);
    }
    // More than three faults: two, then how many more.
    auto many = state;
    many.faults << QStringLiteral("fourth") << QStringLiteral("fifth");
    const auto counted = lapsurgie::ui::video::hud_layouts(sbs, mode, 24, many, video, QFont())[0];
    QVERIFY(lapsurgie::gui_test::hud_findings(counted, strip_rows).isEmpty());
    QVERIFY(lapsurgie::gui_test::items_of(counted, lapsurgie::gui_test::HudRole::fault, 2).isEmpty());
    QCOMPARE(lapsurgie::gui_test::joined(counted, lapsurgie::gui_test::HudRole::more_faults),
             QStringLiteral("+3 more faults"));
  }

  // The checks can fail: each defect put into a good layout is found.
  void hud_findings_find_each_defect() {
    const auto sbs = lapsurgie::video::sbs_layout(SbsMode::full, kEyeWidth, kEyeHeight, 3840, 1080);
    const auto good = lapsurgie::ui::video::hud_layouts(sbs, SbsMode::full, 24, lapsurgie::gui_test::crowded_hud_state(),
                                                        lapsurgie::gui_test::crowded_video(), QFont())[0];
    QVERIFY(lapsurgie::gui_test::hud_findings(good, 48).isEmpty());
    auto found = [&](const std::function<void(lapsurgie::ui::video::HudLayout&)>& spoil, const char* rule) {
      auto layout = good;
      spoil(layout);
      const QStringList findings = lapsurgie::gui_test::hud_findings(layout, 48);
      return !findings.filter(QLatin1String(rule)).isEmpty();
    };
    QVERIFY(found([](auto& l) { l.items[0].font.setPixelSize(200); }, "does not fit"));  // a huge font
    QVERIFY(found([](auto& l) { l.items[1].text += QStringLiteral(" ENGAGED"); }, "does not fit"));
    QVERIFY(found([](auto& l) { l.items[0].rect.translate(-200, 0); }, "outside its eye"));
    QVERIFY(found([](auto& l) { l.items[0].text = QStringLiteral("L  CLUT…"); }, "elided"));
    QVERIFY(found([](auto& l) { l.items[2].rect = l.items[0].rect.translated(8, 8); }, "overlaps"));
    QVERIFY(found([](auto& l) { l.items.last().rect.translate(0, 400); }, "off the warning box"));  // the detail
    QVERIFY(found([](auto& l) { l.items[3].rect.moveTop(l.warning_box.top()); }, "under the warning box"));
    QVERIFY(found([](auto& l) { l.items[0].rect.translate(0, -20); }, "over the timestamp strip"));
    QVERIFY(found([](auto& l) { l.warning_box.translate(0, 600); }, "outside its eye"));
  }

  void crowded_hud_drawn_in_both_eyes_data() { sizes_data(); }

  // The window really shown at the display's size: every text of the
  // layout drawn where the layout says, both eyes alike at the disparity.
  void crowded_hud_drawn_in_both_eyes() {
    QFETCH(int, mode_index);
    const auto mode = static_cast<SbsMode>(mode_index);
    QFETCH(int, width);
    Rig rig(mode, width);
    rig.window.setHudDisparity(24);
    const auto state = lapsurgie::gui_test::crowded_hud_state();
    rig.window.setHudState(state);
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    rig.deliver_plain_frame();
    QTRY_COMPARE(rig.feed.summary().presented, 1u);
    rig.feed.deliverEvent({lapsurgie::devices::video::SourceEventKind::lost, rig.time.steady_ns,
                           lapsurgie::gui_test::long_source_problem().toStdString()});
    QTRY_COMPARE(rig.feed.state(), lapsurgie::ui::video::FeedState::lost);
    rig.time.advance(1.2);
    QTRY_VERIFY(rig.window.warning() && rig.window.warning()->title == QStringLiteral("FROZEN"));

    const auto eyes = rig.window.hudLayouts();
    const auto video = rig.window.hudVideo();
    QVERIFY(video.stamp_strip_share > 0.0);
    for (const auto& eye : eyes) {
      const QStringList findings = lapsurgie::gui_test::hud_findings(eye, 32 * 1080 / kEyeHeight);
      QVERIFY2(findings.isEmpty(), qPrintable(findings.join(QLatin1Char('\n'))));
      lapsurgie::gui_test::check_crowded_texts(eye, state, video, mode == SbsMode::half ? 0.5 : 1.0);
      if (QTest::currentTestFailed()) return;
    }
    const QImage image = rig.window.grab().toImage();
    save(image, QStringLiteral("hmd_hud_crowded_%1.png").arg(QString::fromLatin1(to_string(mode).data())));
    for (const auto& eye : eyes) {
      for (const auto& item : eye.items) {
        // The text's own colour in its rect, and its band around it.
        const int text = count_near(image, item.text_rect, item.foreground);
        QVERIFY2(text >= std::max(8, static_cast<int>(item.text.size())), qPrintable(QStringLiteral("\"%1\": %2 text pixels")
                                                                              .arg(item.text).arg(text)));
        if (item.background.isValid() && item.background.alpha() == 255) {
          const int band = count_near(image, item.rect, item.background);
          QVERIFY2(band * 4 >= item.rect.width() * item.rect.height(),
                   qPrintable(QStringLiteral("\"%1\": %2 band pixels").arg(item.text).arg(band)));
        }
      }
    }
    const auto sbs = rig.window.view()->currentLayout();
    const auto disparity = lapsurgie::video::hud_disparity(mode, 24);
    const EyeComparison compared = compare_eyes(image, sbs, disparity.left_dx, disparity.right_dx, kPlainEye.fill);
    QVERIFY2(compared.hud_pixels > 50000, qPrintable(QStringLiteral("HUD pixels: %1").arg(compared.hud_pixels)));
    QCOMPARE(compared.mismatches, 0);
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
