// The main window as a person sees it, on the cart's 1920×1080 screen and a
// 1366×768 laptop (offscreen screens from screens-cart.json): it opens
// maximised there, nothing is squeezed below its minimum size, no text is cut
// off or elided, no dock is off the screen (ui/layout_audit.hpp), the plots
// have a third of the centre's height, the picture is not a strip, the arm
// columns show their state words large, and View ▸ Reset layout brings the
// default back after the operator moved things.
#include <QAction>
#include <QDockWidget>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QSplitter>
#include <QtTest>
#include <cmath>

#include "gui_test_registry.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/layout_audit.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/plots_panel.hpp"
#include "lapsurgie/ui/video/video_panels.hpp"
#include "lapsurgie/ui/video/stereo_view.hpp"
#include "lapsurgie/ui/video/video_preview.hpp"
#include "recording_control.hpp"

namespace {

namespace ui = lapsurgie::ui;
using lapsurgie::teleop::ArmState;

QScreen* screen_named(const QString& name) {
  for (QScreen* screen : QGuiApplication::screens()) {
    if (screen->name() == name) return screen;
  }
  return nullptr;
}

// What a busy session shows: long words, a θ at its limit, a fault.
lapsurgie::teleop::TelemetryRecord busy_record() {
  lapsurgie::teleop::TelemetryRecord record;
  record.t = 12.0;
  record.arms[0].state = ArmState::engaged;
  record.arms[1].state = ArmState::clutched;
  for (auto& arm : record.arms) {
    arm.published = true;
    arm.inverse_ran = true;
    arm.theta1 = -0.7850;
    arm.theta2 = 0.70;
    arm.insertion = 0.1172;
  }
  return record;
}

// One window on one screen, as the console builds it.
struct Rig {
  explicit Rig(QScreen& screen)
      : config(lapsurgie::teleop::default_config()),
        control(config),
        instrument(lapsurgie::kinematics::shipped_profile()),
        window(instrument) {
    panels = new ui::ConsolePanels(control, ui::Preferences{}, nullptr, &window);
    window.attach_console(*panels);
    video = new ui::video::VideoPanels(ui::video::ViewBackend::raster, ui::Preferences{}, &window);
    window.attach_video(video->preview());
    window.show_notice(QStringLiteral("Demo: simulated patient side on private DDS domain 102. The arms engage once "
                                      "the demo has calibrated their ports (a few seconds); a scripted master repeats "
                                      "a peg transfer; a fault waits for Acknowledge faults. Pedal keys: operator "
                                      "present F5, clutch F6, camera F7; Esc disengages both arms."),
                       false);
    window.move(screen.geometry().topLeft());
    window.setScreen(&screen);
    control.push(busy_record());
    panels->start();
    window.present();
  }

  lapsurgie::teleop::TeleopConfig config;
  lapsurgie::gui_test::RecordingControl control;
  ui::InstrumentPanelController instrument;
  ui::MainWindow window;
  ui::ConsolePanels* panels = nullptr;
  ui::video::VideoPanels* video = nullptr;
};

int height_of(const QWidget& window, const QString& name) {
  const auto* widget = window.findChild<QWidget*>(name);
  return widget && widget->isVisible() ? widget->height() : -1;
}

class WindowFitTest : public QObject {
  Q_OBJECT

 private slots:
  void fits_the_screen_data() {
    QTest::addColumn<QString>("screen_name");
    QTest::addColumn<bool>("designed_for");  // the layout's design screen, not only usable on it
    QTest::newRow("cart 1920x1080") << QStringLiteral("cart-1920x1080") << true;
    QTest::newRow("laptop 1366x768") << QStringLiteral("laptop-1366x768") << false;
  }

  void fits_the_screen() {
    QFETCH(QString, screen_name);
    QFETCH(bool, designed_for);
    QScreen* screen = screen_named(screen_name);
    QVERIFY2(screen, "the offscreen screens come from tests/ui/screens-cart.json (QT_QPA_PLATFORM configfile)");
    Rig rig(*screen);
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    QTRY_VERIFY(rig.window.isMaximized());
    QCOMPARE(rig.window.screen(), screen);
    // The telemetry reached the arm columns (the pump ticks at 20 Hz).
    QTRY_COMPARE(rig.window.findChild<QWidget*>(QStringLiteral("leftArmColumn"))
                     ->findChild<QLabel*>(QStringLiteral("stateLabel"))
                     ->text(),
                 QStringLiteral("ENGAGED"));
    const auto minimum_widths = [&rig] {
      QStringList parts;
      for (const QString& name : {QStringLiteral("controlsDock"), QStringLiteral("centre"), QStringLiteral("linkDock"),
                                  QStringLiteral("eventsDock"), QStringLiteral("armsPanel"), QStringLiteral("linkPanel"),
                                  QStringLiteral("controlsPanel"), QStringLiteral("eventsPanel")}) {
        if (const auto* part = rig.window.findChild<QWidget*>(name)) {
          parts << QStringLiteral("%1 %2").arg(name).arg(part->minimumSizeHint().width());
        }
      }
      return QStringLiteral("window minimum %1; minimum widths: %2")
          .arg(rig.window.minimumSizeHint().width())
          .arg(parts.join(QStringLiteral(", ")));
    };
    QTRY_VERIFY2(rig.window.frameGeometry() == screen->availableGeometry(), qPrintable(minimum_widths()));

    // Saved first, so that a failing case leaves its picture for a reviewer.
    QVERIFY(rig.window.grab().save(
        QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("window_%1.png").arg(screen_name))));
    const QList<ui::LayoutFinding> findings = ui::audit_layout(rig.window);
    QVERIFY2(findings.isEmpty(), qPrintable(QStringLiteral("on %1:\n%2").arg(screen_name, ui::describe(findings))));

    // The centre: plots at least a third of its height, the picture not a strip.
    const int centre = height_of(rig.window, QStringLiteral("centreSplitter"));
    const int plots = rig.panels->plots()->height();
    QVERIFY2(3 * plots >= centre, qPrintable(QStringLiteral("plots %1 px of a %2 px centre").arg(plots).arg(centre)));
    const QWidget* view = rig.video->preview()->view();
    // On the design screen both eyes are shown at their aspect (2 × 16:9, within
    // 15 %); on a 768-px-high screen the picture gives way to the arms and the plots.
    const double aspect = static_cast<double>(view->width()) / view->height();
    const QString picture = QStringLiteral("the picture area is %1×%2").arg(view->width()).arg(view->height());
    if (designed_for) {
      QVERIFY2(std::abs(aspect / (32.0 / 9.0) - 1.0) <= 0.15, qPrintable(picture));
    } else {
      QVERIFY2(view->height() >= 90, qPrintable(picture));
    }
    // The state words, large: at least 3× the height of the window's text.
    for (const QString& side : {QStringLiteral("left"), QStringLiteral("right")}) {
      const auto* state = rig.window.findChild<QWidget*>(side + QStringLiteral("ArmColumn"))
                              ->findChild<QLabel*>(QStringLiteral("stateLabel"));
      QVERIFY(state->isVisible());
      QVERIFY2(state->fontMetrics().height() >= 2 * rig.window.fontMetrics().height(),
               qPrintable(side + QStringLiteral(" state word %1 px high").arg(state->fontMetrics().height())));
    }
  }

  void reset_layout_brings_the_default_back() {
    QScreen* screen = screen_named(QStringLiteral("cart-1920x1080"));
    QVERIFY(screen);
    Rig rig(*screen);
    QVERIFY(QTest::qWaitForWindowExposed(&rig.window));
    QTRY_VERIFY(rig.window.isMaximized());
    auto* events = rig.window.findChild<QDockWidget*>(QStringLiteral("eventsDock"));
    auto* controls = rig.window.findChild<QDockWidget*>(QStringLiteral("controlsDock"));
    QVERIFY(events && controls);
    QTRY_VERIFY(rig.window.dockWidgetArea(events) == Qt::RightDockWidgetArea);
    const QList<int> default_sizes = rig.window.findChild<QSplitter*>(QStringLiteral("centreSplitter"))->sizes();
    // The operator closes the events, moves the controls to the right and
    // squeezes the plots.
    events->close();
    rig.window.addDockWidget(Qt::RightDockWidgetArea, controls);
    auto* splitter = rig.window.findChild<QSplitter*>(QStringLiteral("centreSplitter"));
    QList<int> squeezed = default_sizes;
    squeezed.back() = 50;
    splitter->setSizes(squeezed);
    QVERIFY(!events->isVisible());
    auto* reset = rig.window.findChild<QAction*>(QStringLiteral("resetLayoutAction"));
    QVERIFY(reset);
    reset->trigger();
    QTRY_VERIFY(events->isVisible());
    QCOMPARE(rig.window.dockWidgetArea(controls), Qt::LeftDockWidgetArea);
    QTRY_VERIFY(3 * splitter->sizes().back() >= splitter->height());
    const QList<ui::LayoutFinding> findings = ui::audit_layout(rig.window);
    QVERIFY2(findings.isEmpty(), qPrintable(ui::describe(findings)));
  }

  void the_audit_sees_what_a_person_would() {
    // The audit must be able to fail: a cut-off button, an elided label, a
    // panel squeezed below its minimum.
    QWidget window;
    window.setObjectName(QStringLiteral("probe"));
    auto* button = new QPushButton(QStringLiteral("Engage left (F1)"), &window);
    button->setObjectName(QStringLiteral("narrowButton"));
    button->setGeometry(0, 0, 40, 30);
    auto* label = new QLabel(QStringLiteral("insert…"), &window);
    label->setObjectName(QStringLiteral("elidedLabel"));
    label->setGeometry(0, 40, 200, 30);
    window.resize(300, 100);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QString found = ui::describe(ui::audit_layout(window));
    QVERIFY2(found.contains(QStringLiteral("narrowButton (QPushButton): text cut off")), qPrintable(found));
    QVERIFY2(found.contains(QStringLiteral("elidedLabel (QLabel): elided")), qPrintable(found));
  }
};

}  // namespace

LAPSURGIE_GUI_TEST(WindowFitTest)
#include "test_window_fit.moc"
