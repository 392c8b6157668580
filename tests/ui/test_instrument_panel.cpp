// The instrument panel in the real main window, driven through the keyboard
// like a technician would, checked against the forward map computed here.
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QMessageBox>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/ui/instrument_panel.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"

namespace {

namespace kin = lapsurgie::kinematics;
using lapsurgie::math::deg_to_rad;
using lapsurgie::math::rad_to_deg;

// The result labels show two decimals; the typed fields carry three, so the
// typed target differs from the constructed one by far less than this.
constexpr double kDisplayStep = 0.01;

// A handle pose whose chain has the given passive angles, from the inverse
// formulas of kinematics.md: R_h1 = S0 Rx(ψ) Ry(−θ1) Rz(−θ2),
// x_h1 = x_h2 + l12 · S0 Rx(ψ) Ry(−θ1) e_x, x_h2 = x_rcm − l0 s.
Eigen::Isometry3d handle_pose(const kin::InstrumentProfile& profile, const Eigen::Vector3d& rcm,
                              const Eigen::Vector3d& shaft, double l0, double psi, double theta1,
                              double theta2) {
  const Eigen::Vector3d s = shaft.normalized();
  const Eigen::Vector3d y = s.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d s0;
  s0 << s, y, s.cross(y);
  const Eigen::Matrix3d turned = s0 * lapsurgie::math::rot_x(psi) * lapsurgie::math::rot_y(-theta1);
  Eigen::Isometry3d base_T_h1 = Eigen::Isometry3d::Identity();
  base_T_h1.linear() = turned * lapsurgie::math::rot_z(-theta2);
  base_T_h1.translation() = rcm - l0 * s + profile.l12 * turned.col(0);
  return base_T_h1;
}

struct TypedTarget {
  Eigen::Vector3d tip_mm;
  Eigen::Vector3d roll_pitch_yaw_deg;
  Eigen::Vector3d rcm_mm;
};

// base_R_tt = Rz(yaw) · Ry(pitch) · Rx(roll), solved for the three angles.
Eigen::Vector3d roll_pitch_yaw_deg(const Eigen::Matrix3d& r) {
  return {rad_to_deg(std::atan2(r(2, 1), r(2, 2))), rad_to_deg(std::asin(-r(2, 0))),
          rad_to_deg(std::atan2(r(1, 0), r(0, 0)))};
}

TypedTarget typed_target(const kin::ForwardResult& forward, const Eigen::Vector3d& rcm) {
  return {forward.base_T_tt.translation() * 1000.0, roll_pitch_yaw_deg(forward.base_T_tt.linear()),
          rcm * 1000.0};
}

}  // namespace

class InstrumentPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void init();
  void cleanup();
  void fresh_window_shows_ok_and_the_reference_note();
  void typed_target_shows_the_forward_map_angles();
  void target_beyond_the_limits_is_limited();
  void tip_at_the_port_is_invalid();
  void bad_profile_names_file_key_and_rule();

 private:
  QLabel* label(const char* name) const;
  void type_value(const char* field_name, double value) const;
  void type_target(const TypedTarget& target) const;
  static double shown_number(const QLabel* shown);

  std::unique_ptr<lapsurgie::ui::InstrumentPanelController> controller_;
  std::unique_ptr<lapsurgie::ui::MainWindow> window_;
};

void InstrumentPanelTest::init() {
  controller_ = std::make_unique<lapsurgie::ui::InstrumentPanelController>(kin::shipped_profile());
  window_ = std::make_unique<lapsurgie::ui::MainWindow>(*controller_);
  window_->resize(1280, 800);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void InstrumentPanelTest::cleanup() {
  window_.reset();
  controller_.reset();
}

QLabel* InstrumentPanelTest::label(const char* name) const {
  auto* found = window_->findChild<QLabel*>(QString::fromLatin1(name));
  if (!found) qFatal("no label '%s' in the main window", name);
  return found;
}

// Select all, type, Enter: what a technician does.
void InstrumentPanelTest::type_value(const char* field_name, double value) const {
  auto* field = window_->findChild<QDoubleSpinBox*>(QString::fromLatin1(field_name));
  if (!field) qFatal("no field '%s' in the main window", field_name);
  field->setFocus();
  QTest::keyClick(field, Qt::Key_A, Qt::ControlModifier);
  QTest::keyClicks(field, field->locale().toString(value, 'f', field->decimals()));
  QTest::keyClick(field, Qt::Key_Return);
}

void InstrumentPanelTest::type_target(const TypedTarget& target) const {
  type_value("rcmX", target.rcm_mm.x());
  type_value("rcmY", target.rcm_mm.y());
  type_value("rcmZ", target.rcm_mm.z());
  type_value("tipX", target.tip_mm.x());
  type_value("tipY", target.tip_mm.y());
  type_value("tipZ", target.tip_mm.z());
  type_value("tipRoll", target.roll_pitch_yaw_deg.x());
  type_value("tipPitch", target.roll_pitch_yaw_deg.y());
  type_value("tipYaw", target.roll_pitch_yaw_deg.z());
}

double InstrumentPanelTest::shown_number(const QLabel* shown) {
  bool ok = false;
  const double value = shown->locale().toDouble(shown->text(), &ok);
  return ok ? value : std::nan("");
}

void InstrumentPanelTest::fresh_window_shows_ok_and_the_reference_note() {
  QTRY_COMPARE(label("resultStatus")->text(), QStringLiteral("ok"));
  QVERIFY(std::isfinite(shown_number(label("resultTheta1"))));
  QVERIFY(std::isfinite(shown_number(label("resultInsertion"))));

  const QLabel* note = label("profileNote");
  QVERIFY(note->isVisible());
  QVERIFY(note->text().contains(QStringLiteral("REFERENCE VALUES")));
  QVERIFY(note->text().contains(QStringLiteral("not measured")));
  const QLocale shown_locale = label("profileL12")->locale();
  QCOMPARE(label("profileL12")->text(), shown_locale.toString(50.0, 'f', 2) + QStringLiteral(" mm"));
  QCOMPARE(label("profileThetaMax")->text(),
           shown_locale.toString(45.0, 'f', 2) + QStringLiteral(" °"));
}

void InstrumentPanelTest::typed_target_shows_the_forward_map_angles() {
  const kin::InstrumentProfile& profile = kin::shipped_profile();
  const Eigen::Vector3d rcm(0.0125, -0.030, 0.005);
  const Eigen::Isometry3d handle =
      handle_pose(profile, rcm, Eigen::Vector3d(0.3, 0.2, -1.0), 0.29, deg_to_rad(25.0),
                  deg_to_rad(10.0), deg_to_rad(-20.0));
  const kin::ForwardResult forward = kin::forward_map(profile, handle, rcm);
  QVERIFY2(forward.ok() && forward.within_limits, forward.error.c_str());
  // The construction is only a means; the expectation is the forward map's.
  QVERIFY(std::abs(rad_to_deg(forward.theta1) - 10.0) < 1e-6);
  QVERIFY(std::abs(rad_to_deg(forward.theta2) + 20.0) < 1e-6);
  const TypedTarget target = typed_target(forward, rcm);
  QVERIFY2(std::abs(target.roll_pitch_yaw_deg.y()) < 80.0, "pitch too close to the gimbal lock");

  type_target(target);

  QTRY_COMPARE(label("resultStatus")->text(), QStringLiteral("ok"));
  QTRY_VERIFY2(std::abs(shown_number(label("resultTheta1")) - rad_to_deg(forward.theta1)) <=
                   kDisplayStep,
               qPrintable(label("resultTheta1")->text()));
  QVERIFY2(std::abs(shown_number(label("resultTheta2")) - rad_to_deg(forward.theta2)) <=
               kDisplayStep,
           qPrintable(label("resultTheta2")->text()));
  QVERIFY2(std::abs(shown_number(label("resultInsertion")) - forward.insertion * 1000.0) <=
               kDisplayStep,
           qPrintable(label("resultInsertion")->text()));
  QCOMPARE(label("resultIterations")->text(), QStringLiteral("0"));  // closed form
}

void InstrumentPanelTest::target_beyond_the_limits_is_limited() {
  QTRY_COMPARE(label("resultStatus")->text(), QStringLiteral("ok"));
  const QString ok_style = label("resultStatus")->styleSheet();

  const kin::InstrumentProfile& profile = kin::shipped_profile();
  const Eigen::Vector3d rcm(0.0, 0.0, 0.0);
  const Eigen::Isometry3d handle =
      handle_pose(profile, rcm, Eigen::Vector3d(-0.2, 0.1, -1.0), 0.30, deg_to_rad(-15.0),
                  deg_to_rad(30.0), deg_to_rad(60.0));
  const kin::ForwardResult forward = kin::forward_map(profile, handle, rcm);
  QVERIFY2(forward.ok() && !forward.within_limits, forward.error.c_str());
  QVERIFY(std::abs(rad_to_deg(forward.theta2) - 60.0) < 1e-6);

  type_target(typed_target(forward, rcm));

  QTRY_COMPARE(label("resultStatus")->text(), QStringLiteral("limited"));
  QVERIFY(label("resultStatus")->styleSheet() != ok_style);  // colour backs up the word
  QVERIFY2(label("resultMessage")->text().contains(QStringLiteral("limit")),
           qPrintable(label("resultMessage")->text()));
  // The soft limit lets θ2 overshoot θmax by at most a degree.
  QVERIFY(std::abs(shown_number(label("resultTheta2"))) <= rad_to_deg(profile.theta_max) + 1.0);
}

void InstrumentPanelTest::tip_at_the_port_is_invalid() {
  const TypedTarget at_port{Eigen::Vector3d(10.0, -20.0, 30.0), Eigen::Vector3d(0.0, 90.0, 0.0),
                            Eigen::Vector3d(10.0, -20.0, 30.0)};
  type_target(at_port);

  QTRY_COMPARE(label("resultStatus")->text(), QStringLiteral("invalid"));
  QVERIFY(label("resultMessage")->text().contains(QStringLiteral("port")));
  QCOMPARE(label("resultTheta1")->text(), QStringLiteral("—"));
  QCOMPARE(label("resultWristPosition")->text(), QStringLiteral("—"));
}

void InstrumentPanelTest::bad_profile_names_file_key_and_rule() {
  QTemporaryDir directory;
  QVERIFY(directory.isValid());
  const QString path = directory.filePath(QStringLiteral("negative-l12.json"));
  nlohmann::json document = nlohmann::json::parse(kin::shipped_profile_json());
  document["name"] = "broken";
  document["l12"] = -0.05;
  QFile file(path);
  QVERIFY(file.open(QIODevice::WriteOnly));
  file.write(QByteArray::fromStdString(document.dump(2)));
  file.close();

  lapsurgie::ui::InstrumentPanel* panel = window_->instrument_panel();
  QVERIFY(!panel->load_profile_file(path));

  const QString error = panel->last_error_text();
  QVERIFY2(error.contains(path), qPrintable(error));
  QVERIFY2(error.contains(QStringLiteral("'l12'")), qPrintable(error));
  QVERIFY2(error.contains(QStringLiteral("must be a positive length")), qPrintable(error));

  auto* box = window_->findChild<QMessageBox*>(QStringLiteral("profileErrorBox"));
  QVERIFY(box != nullptr);
  QTRY_VERIFY(box->isVisible());
  QCOMPARE(box->informativeText(), error);
  box->close();

  // The old profile stays in use and on screen.
  QCOMPARE(controller_->profile().name, kin::shipped_profile().name);
  QCOMPARE(label("profileName")->text(), QString::fromStdString(kin::shipped_profile().name));
  QCOMPARE(label("resultStatus")->text(), QStringLiteral("ok"));
}

QTEST_MAIN(InstrumentPanelTest)
#include "test_instrument_panel.moc"
