// The master pad driven with the mouse and keyboard like a person without
// MTMs would: a drag right must move the tip right in the image whatever
// view_R_master is, steps stay small and the hands stay within their range.
#include <QAbstractButton>
#include <QApplication>
#include <QLabel>
#include <QMouseEvent>
#include <QSlider>
#include <QWheelEvent>
#include <QtMath>
#include <QtTest>
#include <memory>

#include "gui_test_registry.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/master_pad.hpp"

namespace {

using lapsurgie::devices::InteractiveHands;
using lapsurgie::teleop::Arm;
using lapsurgie::ui::MasterPad;

Eigen::Isometry3d hand_at(const Eigen::Vector3d& position) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = position;
  return pose;
}

const std::array<Eigen::Isometry3d, 2> kStart{hand_at({-0.12, 0.02, -0.3}), hand_at({0.12, 0.02, -0.3})};

// A view that is not the master frame, so that a pad ignoring view_R_master fails.
lapsurgie::teleop::TeleopConfig tilted_view_config() {
  lapsurgie::teleop::TeleopConfig config = lapsurgie::teleop::default_config();
  config.view_R_master = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  return config;
}

// Offscreen, QTest::mouseMove drops held buttons: events are sent directly.
void send_mouse(QWidget* widget, QEvent::Type type, QPointF position, Qt::MouseButton button,
                Qt::MouseButtons buttons) {
  QMouseEvent event(type, position, widget->mapToGlobal(position), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(widget, &event);
}

// Presses `button` at `from`, moves by `step` `steps` times, releases.
void drag(QWidget* widget, Qt::MouseButton button, QPointF from, QPointF step, int steps) {
  send_mouse(widget, QEvent::MouseButtonPress, from, button, button);
  QPointF position = from;
  for (int i = 0; i < steps; ++i) {
    position += step;
    send_mouse(widget, QEvent::MouseMove, position, Qt::NoButton, button);
  }
  send_mouse(widget, QEvent::MouseButtonRelease, position, button, Qt::NoButton);
}

void turn_wheel(QWidget* widget, int angle_delta) {
  const QPointF position(widget->width() / 2.0, widget->height() / 2.0);
  QWheelEvent event(position, widget->mapToGlobal(position), QPoint(), QPoint(0, angle_delta), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(widget, &event);
}

}  // namespace

class MasterPadTest : public QObject {
  Q_OBJECT

 private:
  lapsurgie::teleop::TeleopConfig config_ = tilted_view_config();
  std::shared_ptr<InteractiveHands> hands_;

  // The hand's displacement since the start, seen in the view frame.
  Eigen::Vector3d view_displacement(Arm arm) const {
    const Eigen::Vector3d master_displacement =
        hands_->pose(arm).translation() - kStart[lapsurgie::teleop::index_of(arm)].translation();
    return config_.view_R_master * master_displacement;
  }

  static QWidget* canvas_of(MasterPad& pad) { return pad.findChild<QWidget*>(QStringLiteral("masterPadCanvas")); }

  static void show(MasterPad& pad) {
    pad.resize(560, 360);
    pad.show();
    QVERIFY(QTest::qWaitForWindowExposed(&pad));
  }

 private slots:
  void init() { hands_ = std::make_shared<InteractiveHands>(kStart); }

  void dragRightMovesTheTipRightInTheImage() {
    MasterPad pad(hands_, config_);
    show(pad);
    QWidget* canvas = canvas_of(pad);
    QVERIFY(canvas);
    QCOMPARE(pad.selectedArm(), Arm::left);
    drag(canvas, Qt::LeftButton, QPointF(100, 100), QPointF(4, 0), 5);  // 20 px right
    const double expected_m = 20 * MasterPad::kGainMPerPixel;
    QVERIFY2(view_displacement(Arm::left).isApprox(Eigen::Vector3d(expected_m, 0, 0), 1e-9),
             "view_R_master · Δmaster_p must point along +x view");
    QVERIFY(pad.viewOffset(Arm::left).isApprox(Eigen::Vector3d(expected_m, 0, 0), 1e-9));
    QVERIFY(hands_->pose(Arm::left).linear().isApprox(kStart[0].linear()));
    QCOMPARE(hands_->pose(Arm::right).translation(), kStart[1].translation());

    drag(canvas, Qt::LeftButton, QPointF(100, 100), QPointF(0, 3), 4);  // 12 px down: +y view
    QVERIFY(view_displacement(Arm::left).isApprox(Eigen::Vector3d(expected_m, 12 * MasterPad::kGainMPerPixel, 0),
                                                  1e-9));
    QVERIFY(pad.findChild<QLabel*>(QStringLiteral("gainLabel"))->text().contains(QStringLiteral("0.5 mm")));
  }

  void wheelAndRightDragMoveInDepth() {
    MasterPad pad(hands_, config_);
    show(pad);
    QWidget* canvas = canvas_of(pad);
    turn_wheel(canvas, 120);  // one notch away: forward
    QVERIFY(view_displacement(Arm::left).isApprox(Eigen::Vector3d(0, 0, MasterPad::kWheelStepM), 1e-9));
    turn_wheel(canvas, -240);
    QVERIFY(view_displacement(Arm::left).isApprox(Eigen::Vector3d(0, 0, -MasterPad::kWheelStepM), 1e-9));
    drag(canvas, Qt::RightButton, QPointF(100, 100), QPointF(0, -5), 2);  // 10 px up: forward
    const double z = -MasterPad::kWheelStepM + 10 * MasterPad::kGainMPerPixel;
    QVERIFY(view_displacement(Arm::left).isApprox(Eigen::Vector3d(0, 0, z), 1e-9));
    QVERIFY(pad.viewOffset(Arm::left).isApprox(Eigen::Vector3d(0, 0, z), 1e-9));
  }

  void keysAndButtonsSelectTheArm() {
    MasterPad pad(hands_, config_);
    show(pad);
    QTest::keyClick(&pad, Qt::Key_2);
    QCOMPARE(pad.selectedArm(), Arm::right);
    QVERIFY(pad.findChild<QAbstractButton*>(QStringLiteral("rightArmButton"))->isChecked());
    drag(canvas_of(pad), Qt::LeftButton, QPointF(300, 100), QPointF(-2, 0), 3);
    QVERIFY(pad.viewOffset(Arm::right).isApprox(Eigen::Vector3d(-6 * MasterPad::kGainMPerPixel, 0, 0), 1e-9));
    QCOMPARE(pad.viewOffset(Arm::left), Eigen::Vector3d::Zero().eval());
    QCOMPARE(hands_->pose(Arm::left).translation(), kStart[0].translation());
    QTest::keyClick(&pad, Qt::Key_1);
    QCOMPARE(pad.selectedArm(), Arm::left);
    QTest::mouseClick(pad.findChild<QAbstractButton*>(QStringLiteral("rightArmButton")), Qt::LeftButton);
    QCOMPARE(pad.selectedArm(), Arm::right);
    QVERIFY(!pad.findChild<QAbstractButton*>(QStringLiteral("leftArmButton"))->isChecked());
  }

  void sliderAndKeysSetTheGripperInRadians() {
    MasterPad pad(hands_, config_);
    show(pad);
    auto* slider = pad.findChild<QSlider*>(QStringLiteral("gripperSlider"));
    QVERIFY(slider);
    QCOMPARE(slider->maximum(), 60);
    slider->setValue(30);
    QCOMPARE(hands_->gripper(Arm::left), qDegreesToRadians(30.0));
    QTest::keyClick(&pad, Qt::Key_O);
    QCOMPARE(hands_->gripper(Arm::left), qDegreesToRadians(60.0));
    QCOMPARE(slider->value(), 60);
    QTest::keyClick(&pad, Qt::Key_C);
    QCOMPARE(hands_->gripper(Arm::left), 0.0);
    QTest::keyClick(&pad, Qt::Key_O);
    // The other arm's gripper is its own; the slider shows the selected arm's.
    QTest::keyClick(&pad, Qt::Key_2);
    QCOMPARE(slider->value(), 0);
    QCOMPARE(hands_->gripper(Arm::right), 0.0);
    slider->setValue(15);
    QCOMPARE(hands_->gripper(Arm::right), qDegreesToRadians(15.0));
    QCOMPARE(hands_->gripper(Arm::left), qDegreesToRadians(60.0));
    QTest::keyClick(&pad, Qt::Key_1);
    QCOMPARE(slider->value(), 60);
  }

  void movesAreSmallStepsAndStopAtTheEdge() {
    MasterPad pad(hands_, config_);
    show(pad);
    QWidget* canvas = canvas_of(pad);
    auto* edge = pad.findChild<QLabel*>(QStringLiteral("edgeMessage"));
    QVERIFY(edge);
    QVERIFY(!edge->isVisible());
    // One violent flick: one short step, never a jump the supervisor would fault.
    drag(canvas, Qt::LeftButton, QPointF(10, 10), QPointF(2000, 0), 1);
    QVERIFY(std::abs(pad.viewOffset(Arm::left).x() - MasterPad::kMaxStepM) < 1e-12);
    Eigen::Vector3d last = hands_->pose(Arm::left).translation();
    send_mouse(canvas, QEvent::MouseButtonPress, QPointF(10, 10), Qt::LeftButton, Qt::LeftButton);
    for (int i = 1; i <= 200; ++i) {
      send_mouse(canvas, QEvent::MouseMove, QPointF(10 + 9 * i, 10 + 3 * i), Qt::NoButton, Qt::LeftButton);
      const Eigen::Vector3d now = hands_->pose(Arm::left).translation();
      QVERIFY((now - last).norm() <= MasterPad::kMaxStepM + 1e-12);
      last = now;
    }
    send_mouse(canvas, QEvent::MouseButtonRelease, QPointF(1810, 610), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(pad.viewOffset(Arm::left).x(), MasterPad::kRangeM);
    QCOMPARE(pad.viewOffset(Arm::left).y(), MasterPad::kRangeM);
    QVERIFY(view_displacement(Arm::left).isApprox(Eigen::Vector3d(MasterPad::kRangeM, MasterPad::kRangeM, 0), 1e-9));
    QVERIFY(pad.atEdge());
    QVERIFY(edge->isVisible());
    QVERIFY(edge->text().contains(QStringLiteral("edge")));
    // Back inside: the message goes.
    drag(canvas, Qt::LeftButton, QPointF(100, 100), QPointF(-4, -4), 1);
    QVERIFY(!pad.atEdge());
    QVERIFY(!edge->isVisible());
  }

  void withoutHandsThePadIsInactive() {
    MasterPad pad(nullptr, config_);
    QVERIFY(!pad.isEnabled());
    pad.moveSelectedHand(Eigen::Vector3d(0.001, 0, 0));
    QCOMPARE(pad.viewOffset(Arm::left), Eigen::Vector3d::Zero().eval());
    QVERIFY(pad.findChild<QLabel*>(QStringLiteral("edgeMessage"))->text().contains(QStringLiteral("inactive")));
  }

  void grabIsSavedAsAnArtifact() {
    MasterPad pad(hands_, config_);
    show(pad);
    QWidget* canvas = canvas_of(pad);
    drag(canvas, Qt::LeftButton, QPointF(100, 100), QPointF(3, 2), 12);
    turn_wheel(canvas, 360);
    QTest::keyClick(&pad, Qt::Key_O);
    QTest::keyClick(&pad, Qt::Key_2);
    drag(canvas, Qt::LeftButton, QPointF(300, 100), QPointF(-3, 1), 8);
    const QString path = QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("master_pad.png"));
    QVERIFY(pad.grab().save(path));
    QVERIFY(QFileInfo(path).size() > 0);
  }
};

LAPSURGIE_GUI_TEST(MasterPadTest)
#include "test_master_pad.moc"
