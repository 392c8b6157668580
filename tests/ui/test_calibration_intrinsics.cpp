// The intrinsics wizard walked page by page, offscreen, on simulated views
// of the ChArUco board (known lens): the camera choice, refusals shown, the
// focal length within 0.5 %, the file read back.
#include <QComboBox>
#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>
#include <vector>

#include "gui_test_registry.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/ui/calibration/intrinsics_wizard.hpp"
#include "test_calibration_frames.hpp"

namespace {

using namespace lapsurgie::gui_test;
using lapsurgie::ui::calibration::CalibrationFrameSource;
using lapsurgie::ui::calibration::CalibrationWizard;
using lapsurgie::ui::calibration::IntrinsicsWizard;
using lapsurgie::ui::calibration::IntrinsicsWizardInputs;

struct Scene {
  cal::CharucoBoardSpec board = cal::shipped_charuco_board();
  cal::CameraIntrinsics camera = test_camera(560.0);

  [[nodiscard]] cal::GrayImage view(const Eigen::Isometry3d& cam_T_board, std::uint32_t seed,
                                    double blur_sigma_px = 0.0) const {
    cal::ImageEffects effects;
    effects.noise_sigma = 1.5;
    effects.blur_sigma_px = blur_sigma_px;
    effects.seed = seed;
    return cal::render_charuco_view(board, camera, cam_T_board, effects);
  }
  /// The board across the image (5 × 4 places), tilted a different way at each.
  [[nodiscard]] std::vector<Eigen::Isometry3d> sweep() const {
    std::vector<Eigen::Isometry3d> poses;
    const double xs[] = {-0.021, -0.010, 0.0, 0.010, 0.021};
    const double ys[] = {-0.015, -0.005, 0.005, 0.015};
    int i = 0;
    for (const double y : ys) {
      for (const double x : xs) {
        const double tilt_x = (i % 2 == 0 ? 1.0 : -1.0) * 25.0;
        const double tilt_y = (i % 3 == 0 ? -1.0 : 1.0) * 20.0;
        poses.push_back(facing_board(board, {x, y, 0.075 + 0.005 * (i % 3)}, tilt_x, tilt_y, 10.0 * (i % 4) - 15.0));
        ++i;
      }
    }
    return poses;
  }
};

}  // namespace

class CalibrationIntrinsicsWizardTest : public QObject {
  Q_OBJECT

 private slots:
  void walks_to_the_focal_length_within_half_a_percent_and_saves_it() {
    const Scene scene;
    const QTemporaryDir directory;
    CalibrationFrameSource source;
    IntrinsicsWizardInputs inputs;
    inputs.calibration_directory = directory.path().toStdString();
    // A stricter sharpness rule than the shipped one: the synthetic board
    // loses its markers to blur before it falls under 60.
    inputs.rules.min_sharpness = 200.0;
    IntrinsicsWizard wizard{source, inputs};
    QSignalSpy saved(&wizard, &CalibrationWizard::saved);
    QSignalSpy chosen(&wizard, &IntrinsicsWizard::cameraChosen);
    wizard.show();
    QVERIFY(QTest::qWaitForWindowExposed(&wizard));
    const std::vector<Eigen::Isometry3d> sweep = scene.sweep();

    // 1) What you need: the camera is to be chosen, and images to come.
    push(source, scene.view(sweep[7], 1));
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY2(wizard.prerequisitesPage()->problemText().contains(QStringLiteral("choose it above")),
             qPrintable(wizard.prerequisitesPage()->problemText()));
    auto* choice = wizard.prerequisitesPage()->findChild<QComboBox*>(QStringLiteral("cameraChoice"));
    QVERIFY(choice != nullptr);
    choice->setCurrentIndex(choice->findData(QStringLiteral("endoscope")));
    QCOMPARE(chosen.count(), 1);
    QCOMPARE(wizard.camera(), QStringLiteral("endoscope"));
    QTRY_VERIFY(next_button(wizard)->isEnabled());
    QVERIFY(enter_capture(wizard));
    auto* capture = wizard.capturePage();

    // 2) Capture: the board half hidden, then blurred, refused with the reason.
    cal::ImageEffects covered;
    covered.occluder = cal::PixelRect{0, 0, 640, 260};
    QVERIFY(feed(wizard, source, cal::render_charuco_view(scene.board, scene.camera, sweep[7], covered)));
    capture->findChild<QPushButton*>(QStringLiteral("captureButton"))->click();
    QTRY_VERIFY2(label_text(*capture, "refusalLabel").contains(QStringLiteral("board corners seen")),
                 qPrintable(label_text(*capture, "refusalLabel")));
    QVERIFY(feed(wizard, source, scene.view(sweep[15], 2, 1.5)));
    capture->findChild<QPushButton*>(QStringLiteral("captureButton"))->click();
    QTRY_VERIFY2(label_text(*capture, "refusalLabel").contains(QStringLiteral("blurred")),
                 qPrintable(label_text(*capture, "refusalLabel")));
    QCOMPARE(capture->progress().frames_kept, 0);

    // Auto-capture over the sweep; the same view twice is refused.
    set_auto_capture(wizard, true);
    QVERIFY(feed(wizard, source, scene.view(sweep[0], 10)));
    QVERIFY(feed(wizard, source, scene.view(sweep[0], 11)));
    QVERIFY2(label_text(*capture, "liveVerdict").contains(QStringLiteral("too close to capture 1")),
             qPrintable(label_text(*capture, "liveVerdict")));
    for (std::size_t i = 1; i < sweep.size(); ++i) {
      QVERIFY(feed(wizard, source, scene.view(sweep[i], 20 + static_cast<std::uint32_t>(i))));
    }
    QTRY_VERIFY_WITH_TIMEOUT(next_button(wizard)->isEnabled(), 10000);
    qInfo("%s / %s", qPrintable(label_text(*capture, "captureProgress")), qPrintable(label_text(*capture, "coverageLabel")));

    // 3) Review: the lens the simulator used.
    next_button(wizard)->click();
    const auto* result = std::get_if<cal::IntrinsicsResult>(&wizard.reviewedSolution());
    QVERIFY(result != nullptr);
    const auto& k = result->intrinsics;
    qInfo("fx %.2f (truth %.2f), fy %.2f (%.2f), cx %.2f, cy %.2f, rms %.3f px over %d views", k.fx, scene.camera.fx,
          k.fy, scene.camera.fy, k.cx, k.cy, result->rms_reprojection_px, result->frames_used);
    QVERIFY(std::abs(k.fx / scene.camera.fx - 1.0) < 0.005);
    QVERIFY(std::abs(k.fy / scene.camera.fy - 1.0) < 0.005);
    auto* review = wizard.reviewPage();
    QCOMPARE(review->value(QStringLiteral("fx")).split(' ').front().toDouble(), std::round(k.fx * 100.0) / 100.0);
    QCOMPARE(review->value(QStringLiteral("camera")), QStringLiteral("endoscope"));
    const int painted = review->view()->paintedFrames();
    QVERIFY(feed(wizard, source, scene.view(sweep[12], 50)));
    QTRY_VERIFY(review->view()->paintedFrames() > painted);
    wizard.grab().save(QDir(artifacts_dir()).filePath(QStringLiteral("calibration_intrinsics_review.png")));

    // 4) Save: intrinsics-endoscope.json, read back.
    next_button(wizard)->click();
    wizard.savePage()->findChild<QPushButton*>(QStringLiteral("saveButton"))->click();
    QCOMPARE(saved.count(), 1);
    const auto file = cal::intrinsics_file(directory.path().toStdString(), "endoscope");
    QCOMPARE(saved.front().front().toString(), QString::fromStdString(file.string()));
    const auto text = lapsurgie::io::read_text_file(file);
    QVERIFY(text.has_value());
    const auto parsed = cal::parse_intrinsics_file(text.value(), file.string());
    QVERIFY2(parsed.has_value(), parsed.has_value() ? "" : parsed.error().message.c_str());
    QVERIFY(std::abs(parsed->intrinsics.fx - k.fx) < 1e-3);
    QCOMPARE(parsed->camera, std::string("endoscope"));
  }

  void a_board_file_that_is_refused_keeps_next_disabled_with_the_reason() {
    const QTemporaryDir directory;
    const QString board = directory.filePath(QStringLiteral("board.json"));
    QFile file(board);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"kind": "charuco_board", "dictionary": "DICT_4X4_50", "squares": [5, 4], "square_mm": 6})");
    file.close();
    CalibrationFrameSource source;
    IntrinsicsWizardInputs inputs;
    inputs.camera = "endoscope";
    inputs.board_file = board.toStdString();
    inputs.calibration_directory = directory.path().toStdString();
    IntrinsicsWizard wizard{source, inputs};
    QVERIFY(wizard.prerequisitesPage()->findChild<QComboBox*>(QStringLiteral("cameraChoice")) == nullptr);
    push(source, Scene{}.view(Scene{}.sweep()[7], 1));
    QVERIFY(!next_button(wizard)->isEnabled());
    QVERIFY2(wizard.prerequisitesPage()->problemText().contains(board), qPrintable(wizard.prerequisitesPage()->problemText()));
  }
};

LAPSURGIE_GUI_TEST(CalibrationIntrinsicsWizardTest)
#include "test_calibration_intrinsics.moc"
