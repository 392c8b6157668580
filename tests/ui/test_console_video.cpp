// The console window's video, wired as the application wires it: a real
// GStreamer test-pattern source (BGRx for the offscreen raster view) into
// the preview, and the HMD window opened from the preview's button with a
// HUD that follows the session's telemetry and faults.
#include <QPainter>
#include <QPushButton>
#include <QtTest>
#include <cmath>

#include "gui_test_registry.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/video/hmd_window.hpp"
#include "lapsurgie/ui/video/hud.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "lapsurgie/ui/video/video_panels.hpp"
#include "lapsurgie/ui/video/video_preview.hpp"
#include "recording_control.hpp"

namespace {

namespace ui = lapsurgie::ui;
namespace dv = lapsurgie::devices::video;
using lapsurgie::teleop::ArmState;

constexpr int kStreamTimeoutMs = 15000;  // the pipeline's start on a busy machine

lapsurgie::teleop::TelemetryRecord record_with(ArmState left, ArmState right, double left_theta1_rad) {
  lapsurgie::teleop::TelemetryRecord record;
  record.t = 1.0;
  record.arms[0].state = left;
  record.arms[1].state = right;
  record.arms[0].published = record.arms[1].published = true;
  record.arms[0].inverse_ran = record.arms[1].inverse_ran = true;
  record.arms[0].theta1 = left_theta1_rad;
  record.any_fault_latched = right == ArmState::fault;
  return record;
}

class ConsoleVideoTest : public QObject {
  Q_OBJECT

 private slots:
  void thePreviewShowsTheSourceAndTheHmdFollowsTheSession() {
    const auto config = lapsurgie::teleop::default_config();
    lapsurgie::gui_test::RecordingControl control(config);
    ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    ui::MainWindow window(instrument);
    const ui::Preferences preferences;
    auto* panels = new ui::ConsolePanels(control, preferences, nullptr, &window);
    window.attach_console(*panels);
    auto* video = new ui::video::VideoPanels(ui::video::ViewBackend::raster, preferences, &window);
    window.attach_video(video->preview());
    video->follow_session(*panels, {config.arms[0].profile.theta_max, config.arms[1].profile.theta_max});
    panels->start();

    lapsurgie::video::VideoSourceConfig source_config;
    source_config.kind = lapsurgie::video::SourceKind::test_pattern;
    source_config.eye_width = 320;
    source_config.eye_height = 240;
    source_config.fps = 30.0;
    dv::SourceOptions options;
    options.output = ui::video::source_format_for(ui::video::ViewBackend::raster);
    auto source = dv::make_stereo_source(source_config, options);
    QVERIFY2(source, source ? "" : source.error().message.c_str());
    const auto started = video->start(std::move(source).value(), QStringLiteral("test pattern"));
    QVERIFY2(started, started ? "" : started.error().message.c_str());
    window.resize(1440, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));

    // The preview shows stamped frames from the real pipeline.
    QTRY_VERIFY_WITH_TIMEOUT(video->feed().summary().presented >= 5, kStreamTimeoutMs);
    QTRY_VERIFY(video->preview()->statsText().contains(QStringLiteral("presented")));
    QCOMPARE(video->feed().summary().unstamped, 0u);
    // Each new frame on screen is the session's video heartbeat, once per
    // frame (a frame drawn again, or by a second view, is not new).
    QTRY_VERIFY(control.frames_presented >= 5);
    video->feed().refreshSummary();
    QVERIFY(control.frames_presented <= video->feed().summary().presented);

    // The operator opens the HMD window from the preview.
    QVERIFY(!video->hmd());
    video->preview()->hmdButton()->click();
    QVERIFY(video->hmd());
    QTRY_VERIFY(video->hmd()->isVisible());
    QVERIFY(video->preview()->hmdButton()->isChecked());
    QVERIFY(!video->hmd()->testAttribute(Qt::WA_QuitOnClose));  // the console ends with its main window

    // The HUD follows the telemetry: states, and θ1 of the left arm at 42°
    // (past the 40° warning band, under the 45° limit).
    control.push(record_with(ArmState::engaged, ArmState::clutched, 42.0 * M_PI / 180.0));
    QTRY_COMPARE(video->hmd()->hudState().arms[0].state, ArmState::engaged);
    QCOMPARE(video->hmd()->hudState().arms[1].state, ArmState::clutched);
    QCOMPARE(video->hmd()->hudState().arms[0].theta_level, ui::ThetaLevel::warning);
    QCOMPARE(video->hmd()->hudState().arms[0].theta_index, 1);
    QVERIFY(video->hmd()->hudState().faults.isEmpty());

    // A latched fault reaches the HUD with its message.
    lapsurgie::teleop::Event fault;
    fault.arm = lapsurgie::teleop::Arm::right;
    fault.name = "robot_link_lost";
    fault.message = "right robot link lost: no measured state for 51 ms";
    fault.latches = true;
    control.queue_event(fault);
    control.push(record_with(ArmState::engaged, ArmState::fault, 0.0));
    QTRY_COMPARE(video->hmd()->hudState().arms[1].state, ArmState::fault);
    QTRY_VERIFY(!video->hmd()->hudState().faults.isEmpty());
    QVERIFY(video->hmd()->hudState().faults.join(QLatin1Char(' ')).contains(QStringLiteral("robot link lost")));
    QTRY_VERIFY(!video->hmd()->warning().has_value());  // live frames: no FROZEN warning

    // Plain DDS (--insecure): UNSECURED LINK stays in the HUD through later telemetry.
    QVERIFY(!video->hmd()->hudState().unsecured_link);
    video->set_unsecured_link(true);
    QVERIFY(video->hmd()->hudState().unsecured_link);
    control.push(record_with(ArmState::engaged, ArmState::fault, 0.0));
    QTRY_COMPARE(video->hmd()->hudState().arms[0].state, ArmState::engaged);
    QVERIFY(video->hmd()->hudState().unsecured_link);
    {
      // Drawn: the top centre of the eye turns red where the words are.
      const QRect eye(0, 0, 640, 360);
      const auto red_pixels = [&](bool unsecured) {
        QImage image(eye.size(), QImage::Format_RGB32);
        image.fill(Qt::black);
        QPainter painter(&image);
        ui::video::HudState state;
        state.unsecured_link = unsecured;
        ui::video::paint_hud(painter, eye, 0, 1.0, state, ui::video::HudVideo{});
        painter.end();
        int red = 0;
        for (int y = 0; y < eye.height() / 5; ++y) {
          for (int x = eye.width() / 3; x < 2 * eye.width() / 3; ++x) {
            const QColor c = image.pixelColor(x, y);
            if (c.red() > 150 && c.green() < 60) ++red;
          }
        }
        return red;
      };
      QCOMPARE(red_pixels(false), 0);
      QVERIFY(red_pixels(true) > 100);
    }

    const QImage screenshot = window.grab().toImage();
    QVERIFY(screenshot.save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("main_window_video.png"))));

    // Esc on the HMD closes it; the preview's button says so.
    QTest::keyClick(video->hmd(), Qt::Key_Escape);
    QTRY_VERIFY(!video->hmd()->isVisible());
    QVERIFY(!video->preview()->hmdButton()->isChecked());
    window.close();
  }
};

}  // namespace

LAPSURGIE_GUI_TEST(ConsoleVideoTest)
#include "test_console_video.moc"
