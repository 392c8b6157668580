// The RCM wizard walked page by page, offscreen, on the simulated
// calibration camera's images of the trainer board (known truth): missing
// prerequisites, refusals shown, the ports within 1 mm, the file read back.
#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/teleop/types.hpp"
#include "lapsurgie/ui/calibration/rcm_wizard.hpp"
#include "test_calibration_frames.hpp"

namespace {

using namespace lapsurgie::gui_test;
using lapsurgie::teleop::Arm;
using lapsurgie::teleop::index_of;
using lapsurgie::ui::calibration::CalibrationFrameSource;
using lapsurgie::ui::calibration::CalibrationWizard;
using lapsurgie::ui::calibration::RcmWizard;
using lapsurgie::ui::calibration::RcmWizardInputs;

/// The simulated scene: the lid centre at base (0.35, 0, −0.10), axes the
/// base's; the calibration camera above and behind it, looking at it.
struct Scene {
  cal::TrainerBoardSpec board = cal::shipped_trainer_board();
  cal::CameraIntrinsics camera = test_camera(500.0);
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d(Eigen::Translation3d(0.35, 0.0, -0.10));
  Eigen::Isometry3d cam_T_board =
      looking_at({-0.15, 0.02, 0.32}, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0});
  [[nodiscard]] Eigen::Isometry3d base_T_camera() const { return base_T_board * cam_T_board.inverse(); }
  [[nodiscard]] Eigen::Vector3d base_p_port(Arm arm) const { return base_T_board * board.port(arm); }

  [[nodiscard]] cal::GrayImage view(cal::ImageEffects effects = {}, const Eigen::Isometry3d& moved =
                                                                        Eigen::Isometry3d::Identity()) const {
    return cal::render_trainer_board_view(board, camera, cam_T_board * moved, effects);
  }
  [[nodiscard]] RcmWizardInputs inputs(const QString& directory) const {
    RcmWizardInputs inputs;
    inputs.intrinsics = camera;
    inputs.base_T_camera = base_T_camera();
    // Configured 1 mm above the truth, to see the comparison.
    inputs.nominal_base_p_rcm[index_of(Arm::left)] = base_p_port(Arm::left) + Eigen::Vector3d(0, 0, 0.001);
    inputs.calibration_directory = directory.toStdString();
    return inputs;
  }
};

cal::ImageEffects noisy(std::uint32_t seed) {
  cal::ImageEffects effects;
  effects.noise_sigma = 2.0;
  effects.seed = seed;
  return effects;
}

}  // namespace

class CalibrationRcmWizardTest : public QObject {
  Q_OBJECT

 private slots:
  void missing_intrinsics_keep_next_disabled_with_the_reason() {
    const Scene scene;
    const QTemporaryDir directory;
    CalibrationFrameSource source;
    RcmWizardInputs inputs = scene.inputs(directory.path());
    inputs.intrinsics.reset();
    inputs.intrinsics_problem = QStringLiteral("intrinsics-calibration_camera.json: missing");
    RcmWizard wizard{source, inputs};
    wizard.show();
    QVERIFY(QTest::qWaitForWindowExposed(&wizard));
    const auto* page = wizard.prerequisitesPage();
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY2(page->problemText().contains(QStringLiteral("intrinsics-calibration_camera.json: missing")),
             qPrintable(page->problemText()));
    QVERIFY2(page->listText().contains(QStringLiteral("no image received yet")), qPrintable(page->listText()));

    push(source, scene.view());
    QVERIFY(!next_button(wizard)->isEnabled());  // images alone are not enough
    QVERIFY(!page->listText().contains(QStringLiteral("no image received yet")));
  }

  void intrinsics_of_another_image_size_are_refused() {
    const Scene scene;
    const QTemporaryDir directory;
    CalibrationFrameSource source;
    RcmWizardInputs inputs = scene.inputs(directory.path());
    inputs.intrinsics->width = 1280;
    inputs.intrinsics->height = 960;
    RcmWizard wizard{source, inputs};
    push(source, scene.view());
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY2(wizard.prerequisitesPage()->problemText().contains(QStringLiteral("1280 × 960")),
             qPrintable(wizard.prerequisitesPage()->problemText()));
  }

  void walks_to_the_ports_within_a_millimetre_and_saves_them() {
    const Scene scene;
    const QTemporaryDir directory;
    CalibrationFrameSource source;
    source.setLabel(QStringLiteral("simulated calibration camera"));
    RcmWizard wizard{source, scene.inputs(directory.path())};
    QSignalSpy saved(&wizard, &CalibrationWizard::saved);
    wizard.show();
    QVERIFY(QTest::qWaitForWindowExposed(&wizard));

    // 1) What you need: everything but the images, until one comes.
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY(wizard.prerequisitesPage()->problemText().contains(QStringLiteral("simulated calibration camera")));
    push(source, scene.view(noisy(1)));
    QTRY_VERIFY(next_button(wizard)->isEnabled());
    QVERIFY(enter_capture(wizard));
    auto* capture = wizard.capturePage();
    QVERIFY(!next_button(wizard)->isEnabled());

    // 2) Capture: a lid mostly covered, then a blurred one, are refused with the reason.
    cal::ImageEffects covered = noisy(2);
    covered.occluder = cal::PixelRect{0, 0, 640, 400};
    QVERIFY(feed(wizard, source, scene.view(covered)));
    QVERIFY2(label_text(*capture, "liveVerdict").contains(QStringLiteral("would be refused")),
             qPrintable(label_text(*capture, "liveVerdict")));
    capture->findChild<QPushButton*>(QStringLiteral("captureButton"))->click();
    QTRY_VERIFY2(label_text(*capture, "refusalLabel").contains(QStringLiteral("markers seen, 4 needed")),
                 qPrintable(label_text(*capture, "refusalLabel")));
    QCOMPARE(capture->progress().frames_refused, 1);

    cal::ImageEffects blurred = noisy(3);
    blurred.blur_sigma_px = 2.5;
    QVERIFY(feed(wizard, source, scene.view(blurred)));
    capture->findChild<QPushButton*>(QStringLiteral("captureButton"))->click();
    QTRY_VERIFY2(label_text(*capture, "refusalLabel").contains(QStringLiteral("blurred")),
                 qPrintable(label_text(*capture, "refusalLabel")));

    // Auto-capture keeps the good frames; a lid that moved is refused as inconsistent.
    set_auto_capture(wizard, true);
    for (std::uint32_t seed = 10; seed < 14; ++seed) QVERIFY(feed(wizard, source, scene.view(noisy(seed))));
    QTRY_COMPARE(capture->progress().frames_kept, 4);
    QVERIFY(feed(wizard, source, scene.view(noisy(20), Eigen::Isometry3d(Eigen::Translation3d(0.006, 0, 0)))));
    QVERIFY2(label_text(*capture, "liveVerdict").contains(QStringLiteral("board moved")),
             qPrintable(label_text(*capture, "liveVerdict")));
    QCOMPARE(capture->progress().frames_kept, 4);
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY2(label_text(*capture, "solveStatus").contains(QStringLiteral("Not solved")),
             qPrintable(label_text(*capture, "solveStatus")));
    for (std::uint32_t seed = 14; seed < 22; ++seed) QVERIFY(feed(wizard, source, scene.view(noisy(seed))));
    QTRY_VERIFY_WITH_TIMEOUT(next_button(wizard)->isEnabled(), 10000);
    QVERIFY2(label_text(*capture, "solveStatus").contains(QStringLiteral("Solved")),
             qPrintable(label_text(*capture, "solveStatus")));

    // 3) Review: the ports where the simulator put them.
    next_button(wizard)->click();
    QCOMPARE(wizard.currentId(), int(CalibrationWizard::kReviewPage));
    const auto* result = std::get_if<cal::RcmResult>(&wizard.reviewedSolution());
    QVERIFY(result != nullptr);
    for (const Arm arm : lapsurgie::teleop::kArms) {
      const double error = (result->base_p_rcm[index_of(arm)] - scene.base_p_port(arm)).norm();
      qInfo("%s port error %.3f mm", lapsurgie::teleop::to_string(arm).data(), 1e3 * error);
      QVERIFY(error < 0.001);
    }
    auto* review = wizard.reviewPage();
    QVERIFY2(review->value(QStringLiteral("port_left")).endsWith(QStringLiteral(" mm")),
             qPrintable(review->value(QStringLiteral("port_left"))));
    const double from_nominal = review->value(QStringLiteral("port_left_from_nominal")).split(' ').front().toDouble();
    QVERIFY2(std::abs(from_nominal - 1.0) < 1.0, qPrintable(review->value(QStringLiteral("port_left_from_nominal"))));
    QVERIFY(review->value(QStringLiteral("port_right_from_nominal")).contains(QStringLiteral("no configured port")));
    QVERIFY(review->value(QStringLiteral("frames")).startsWith(QString::number(result->frames_used)));
    const int painted = review->view()->paintedFrames();
    QVERIFY(feed(wizard, source, scene.view(noisy(30))));
    QTRY_VERIFY(review->view()->paintedFrames() > painted);
    wizard.grab().save(QDir(artifacts_dir()).filePath(QStringLiteral("calibration_rcm_review.png")));

    // 4) Save: rcm.json in the calibration directory, read back.
    next_button(wizard)->click();
    QCOMPARE(wizard.currentId(), int(CalibrationWizard::kSavePage));
    QVERIFY(!wizard.button(QWizard::FinishButton)->isEnabled());
    wizard.savePage()->findChild<QPushButton*>(QStringLiteral("saveButton"))->click();
    QCOMPARE(saved.count(), 1);
    const auto file = cal::rcm_file(directory.path().toStdString());
    QCOMPARE(saved.front().front().toString(), QString::fromStdString(file.string()));
    QVERIFY(wizard.savePage()->statusText().contains(QStringLiteral("Saved to")));
    QVERIFY(wizard.button(QWizard::FinishButton)->isEnabled());
    const auto text = lapsurgie::io::read_text_file(file);
    QVERIFY(text.has_value());
    const auto parsed = cal::parse_rcm_file(text.value(), file.string());
    QVERIFY2(parsed.has_value(), parsed.has_value() ? "" : parsed.error().message.c_str());
    for (const Arm arm : lapsurgie::teleop::kArms) {
      QVERIFY((parsed->base_p_rcm[index_of(arm)] - result->base_p_rcm[index_of(arm)]).norm() < 1e-5);
    }
  }

  void a_save_that_fails_says_why() {
    const Scene scene;
    const QTemporaryDir directory;
    // A file where the calibration directory should be: nothing can be written into it.
    const QString blocked = directory.filePath(QStringLiteral("not-a-directory"));
    QFile blocker(blocked);
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    CalibrationFrameSource source;
    RcmWizard wizard{source, scene.inputs(blocked)};
    wizard.show();
    QVERIFY(QTest::qWaitForWindowExposed(&wizard));
    push(source, scene.view(noisy(1)));
    QVERIFY(enter_capture(wizard));
    set_auto_capture(wizard, true);
    for (std::uint32_t seed = 40; seed < 51; ++seed) QVERIFY(feed(wizard, source, scene.view(noisy(seed))));
    QTRY_VERIFY_WITH_TIMEOUT(next_button(wizard)->isEnabled(), 10000);
    next_button(wizard)->click();
    next_button(wizard)->click();
    QSignalSpy saved(&wizard, &CalibrationWizard::saved);
    wizard.savePage()->findChild<QPushButton*>(QStringLiteral("saveButton"))->click();
    QCOMPARE(saved.count(), 0);
    QVERIFY2(wizard.savePage()->statusText().startsWith(QStringLiteral("Not saved: ")),
             qPrintable(wizard.savePage()->statusText()));
    QVERIFY(!wizard.button(QWizard::FinishButton)->isEnabled());
  }
};

LAPSURGIE_GUI_TEST(CalibrationRcmWizardTest)
#include "test_calibration_rcm.moc"
