// The registration wizard walked page by page, offscreen, on the simulated
// endoscope's images of the target on the right instrument's tip with the
// robot's tip poses (known base_T_cam): the missing tip pose, a moving
// tool refused, base_T_cam within 0.5° / 2 mm, the file read back.
#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>
#include <array>
#include <vector>

#include "gui_test_registry.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/ui/calibration/registration_wizard.hpp"
#include "test_calibration_frames.hpp"

namespace {

using namespace lapsurgie::gui_test;
using lapsurgie::ui::calibration::CalibrationFrameSource;
using lapsurgie::ui::calibration::CalibrationWizard;
using lapsurgie::ui::calibration::RegistrationWizard;
using lapsurgie::ui::calibration::RegistrationWizardInputs;
using lapsurgie::ui::calibration::TipSample;

struct Scene {
  cal::CharucoBoardSpec target = cal::shipped_charuco_board();
  cal::CameraIntrinsics camera = test_camera(560.0);
  Eigen::Isometry3d base_T_cam = Eigen::Translation3d(0.22, 0.03, 0.18) * rotation_xyz(-150.0, 10.0, -85.0);
  Eigen::Isometry3d tip_T_target = Eigen::Translation3d(0.004, -0.003, 0.012) * rotation_xyz(5.0, -8.0, 30.0);

  struct View {
    cal::GrayImage image;
    TipSample tip;
  };
  /// The target at cam_T_target, the robot reporting the tip that puts it there.
  [[nodiscard]] View view(const Eigen::Isometry3d& cam_T_target, std::uint32_t seed, bool still = true) const {
    cal::ImageEffects effects;
    effects.noise_sigma = 2.0;
    effects.seed = seed;
    return {cal::render_charuco_view(target, camera, cam_T_target, effects),
            TipSample{base_T_cam * cam_T_target * tip_T_target.inverse(), still}};
  }
  [[nodiscard]] Eigen::Isometry3d pose(int i) const {
    // Positions and turns spread over ±20° so that every capture differs by ≥ 5°.
    static const std::array<std::array<double, 5>, 12> poses{{{0.000, 0.000, 0, 0, 0},
                                                              {0.010, 0.000, 20, 0, 10},
                                                              {-0.010, 0.005, -20, 0, -10},
                                                              {0.000, -0.010, 0, 20, 20},
                                                              {0.005, 0.010, 0, -20, -20},
                                                              {-0.012, -0.008, 15, 15, 5},
                                                              {0.012, 0.008, -15, -15, -5},
                                                              {0.000, 0.000, 10, -15, 30},
                                                              {0.008, -0.006, -10, 15, -30},
                                                              {-0.006, 0.006, 22, 8, 0},
                                                              {0.004, 0.002, -8, 22, 15},
                                                              {-0.004, -0.002, 5, -22, -15}}};
    const auto& p = poses.at(static_cast<std::size_t>(i));
    return facing_board(target, {p[0], p[1], 0.085}, p[2], p[3], p[4]);
  }
  [[nodiscard]] RegistrationWizardInputs inputs(const QString& directory) const {
    RegistrationWizardInputs inputs;
    inputs.intrinsics = camera;
    inputs.current_base_T_cam = Eigen::Translation3d(0.0, 0.0, 0.010) * base_T_cam;  // 10 mm off
    inputs.base_p_rcm = {Eigen::Vector3d(0.35, 0.06, -0.10), Eigen::Vector3d(0.35, -0.06, -0.10)};
    inputs.calibration_directory = directory.toStdString();
    return inputs;
  }
};

}  // namespace

class CalibrationRegistrationWizardTest : public QObject {
  Q_OBJECT

 private slots:
  void walks_to_base_T_cam_within_half_a_degree_and_saves_it() {
    const Scene scene;
    const QTemporaryDir directory;
    CalibrationFrameSource source;
    RegistrationWizard wizard{source, scene.inputs(directory.path())};
    QSignalSpy saved(&wizard, &CalibrationWizard::saved);
    wizard.show();
    QVERIFY(QTest::qWaitForWindowExposed(&wizard));

    // 1) Images without a tip pose (robot not connected): Next stays disabled, saying why.
    Scene::View first = scene.view(scene.pose(0), 1);
    push(source, first.image);
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY2(wizard.prerequisitesPage()->problemText().contains(QStringLiteral("Tip pose from the robot")),
             qPrintable(wizard.prerequisitesPage()->problemText()));
    push(source, first.image, first.tip);
    QTRY_VERIFY(next_button(wizard)->isEnabled());
    QVERIFY(enter_capture(wizard));
    auto* capture = wizard.capturePage();

    // 2) A moving tool is refused; so is the same pose again.
    const Scene::View moving = scene.view(scene.pose(1), 2, false);
    QVERIFY(feed(wizard, source, moving.image, moving.tip));
    capture->findChild<QPushButton*>(QStringLiteral("captureButton"))->click();
    QTRY_VERIFY2(label_text(*capture, "refusalLabel").contains(QStringLiteral("tool moving")),
                 qPrintable(label_text(*capture, "refusalLabel")));
    QCOMPARE(capture->progress().frames_kept, 0);

    set_auto_capture(wizard, true);
    QVERIFY(feed(wizard, source, first.image, first.tip));
    QTRY_VERIFY2(capture->progress().frames_kept == 1, qPrintable(label_text(*capture, "liveVerdict")));
    QVERIFY(feed(wizard, source, scene.view(scene.pose(0), 3).image, first.tip));
    QVERIFY2(label_text(*capture, "liveVerdict").contains(QStringLiteral("too close to capture 1")),
             qPrintable(label_text(*capture, "liveVerdict")));

    for (int i = 1; i < 12; ++i) {
      const Scene::View view = scene.view(scene.pose(i), 10 + static_cast<std::uint32_t>(i));
      QVERIFY(feed(wizard, source, view.image, view.tip));
    }
    QTRY_VERIFY_WITH_TIMEOUT(next_button(wizard)->isEnabled(), 10000);
    QVERIFY2(label_text(*capture, "coverageLabel").contains(QStringLiteral("Rotation range")),
             qPrintable(label_text(*capture, "coverageLabel")));

    // 3) Review: base_T_cam where the simulator put the endoscope.
    next_button(wizard)->click();
    const auto* result = std::get_if<cal::RegistrationResult>(&wizard.reviewedSolution());
    QVERIFY(result != nullptr);
    const double rotation_error =
        deg(Eigen::AngleAxisd(result->base_T_cam.linear().transpose() * scene.base_T_cam.linear()).angle());
    const double translation_error = (result->base_T_cam.translation() - scene.base_T_cam.translation()).norm();
    qInfo("registration error %.3f deg, %.3f mm over %d poses", rotation_error, 1e3 * translation_error,
          result->poses_used);
    QVERIFY(rotation_error < 0.5);
    QVERIFY(translation_error < 0.002);
    auto* review = wizard.reviewPage();
    const double change_mm = review->value(QStringLiteral("change")).split(' ').front().toDouble();
    QVERIFY2(std::abs(change_mm - 10.0) < 2.0, qPrintable(review->value(QStringLiteral("change"))));
    QVERIFY(review->value(QStringLiteral("position")).endsWith(QStringLiteral(" mm")));
    const int painted = review->view()->paintedFrames();
    const Scene::View live = scene.view(scene.pose(3), 40);
    QVERIFY(feed(wizard, source, live.image, live.tip));
    QTRY_VERIFY(review->view()->paintedFrames() > painted);
    wizard.grab().save(QDir(artifacts_dir()).filePath(QStringLiteral("calibration_registration_review.png")));

    // 4) Save: registration.json, read back.
    next_button(wizard)->click();
    wizard.savePage()->findChild<QPushButton*>(QStringLiteral("saveButton"))->click();
    QCOMPARE(saved.count(), 1);
    const auto file = cal::registration_file(directory.path().toStdString());
    const auto text = lapsurgie::io::read_text_file(file);
    QVERIFY(text.has_value());
    const auto parsed = cal::parse_registration_file(text.value(), file.string());
    QVERIFY2(parsed.has_value(), parsed.has_value() ? "" : parsed.error().message.c_str());
    QVERIFY((parsed->base_T_cam.translation() - result->base_T_cam.translation()).norm() < 1e-5);
    QVERIFY(Eigen::AngleAxisd(parsed->base_T_cam.linear().transpose() * result->base_T_cam.linear()).angle() < 1e-5);
  }
};

LAPSURGIE_GUI_TEST(CalibrationRegistrationWizardTest)
#include "test_calibration_registration.moc"
