#pragma once
// For the calibration wizard tests: the simulated cameras' images with known
// truth (core synthetic views), fed through the wizards' frame seam, and
// page-by-page helpers. Small images keep each test fast.
#include <QAbstractButton>
#include <QCheckBox>
#include <QLabel>
#include <QPushButton>
#include <QtTest>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/calibration/synthetic.hpp"
#include "lapsurgie/ui/calibration/calibration_frame.hpp"
#include "lapsurgie/ui/calibration/calibration_wizard.hpp"

namespace lapsurgie::gui_test {

namespace cal = lapsurgie::calibration;
namespace calui = lapsurgie::ui::calibration;

inline double rad(double degrees) { return degrees * std::numbers::pi / 180.0; }
inline double deg(double radians) { return radians * 180.0 / std::numbers::pi; }

/// A 640×480 camera with a little barrel distortion (the simulated cameras' kind).
inline cal::CameraIntrinsics test_camera(double fx = 560.0) {
  cal::CameraIntrinsics camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = fx;
  camera.fy = fx * 1.002;
  camera.cx = 322.0;
  camera.cy = 238.5;
  camera.distortion = {-0.05, 0.01, 0.0, 0.0, 0.0};
  return camera;
}

inline Eigen::Isometry3d rotation_xyz(double rx_deg, double ry_deg, double rz_deg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rad(rx_deg), Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(rad(ry_deg), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rad(rz_deg), Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  return pose;
}

/// cam_T_board of a ChArUco board facing the camera, its centre at
/// cam_p_centre, tilted by the angles (deg) about the camera axes. Seen
/// head-on, OpenCV's ChArUco frame is the camera's: x right, y down, z away.
inline Eigen::Isometry3d facing_board(const cal::CharucoBoardSpec& board, const Eigen::Vector3d& cam_p_centre,
                                      double tilt_x, double tilt_y, double turn_z) {
  const Eigen::Vector3d board_p_centre(board.squares_x * board.square_length / 2.0,
                                       board.squares_y * board.square_length / 2.0, 0.0);
  return Eigen::Translation3d(cam_p_centre) * rotation_xyz(tilt_x, tilt_y, turn_z) *
         Eigen::Translation3d(-board_p_centre);
}

/// The camera at `eye` looking at `target` (both in frame w), image down
/// along `down` as far as the view allows: cam_T_w.
inline Eigen::Isometry3d looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                    const Eigen::Vector3d& down) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = down.cross(z).normalized();
  Eigen::Isometry3d w_T_cam = Eigen::Isometry3d::Identity();
  w_T_cam.linear().col(0) = x;
  w_T_cam.linear().col(1) = z.cross(x);
  w_T_cam.linear().col(2) = z;
  w_T_cam.translation() = eye;
  return w_T_cam.inverse();
}

inline void push(calui::CalibrationFrameSource& source, cal::GrayImage image, calui::TipSample tip = {}) {
  static std::int64_t steady_ns = 1'000'000'000;
  steady_ns += 100'000'000;
  source.push(calui::make_calibration_frame(std::move(image), steady_ns, std::move(tip)));
}

/// Pushes a frame and waits until the worker has reported on it.
inline bool feed(calui::CalibrationWizard& wizard, calui::CalibrationFrameSource& source, cal::GrayImage image,
                 calui::TipSample tip = {}) {
  const int before = wizard.analysedFrames();
  push(source, std::move(image), std::move(tip));
  return QTest::qWaitFor([&] { return wizard.analysedFrames() > before; }, 10000);
}

inline QString label_text(const QWidget& parent, const char* name) {
  const auto* label = parent.findChild<QLabel*>(QString::fromLatin1(name));
  return label != nullptr ? label->text() : QStringLiteral("<no label %1>").arg(QString::fromLatin1(name));
}

inline QAbstractButton* next_button(calui::CalibrationWizard& wizard) { return wizard.button(QWizard::NextButton); }

/// Turns auto-capture on (the capture page must be current).
inline void set_auto_capture(calui::CalibrationWizard& wizard, bool on) {
  auto* check = wizard.capturePage()->findChild<QCheckBox*>(QStringLiteral("autoCaptureCheck"));
  QVERIFY(check != nullptr);
  check->setChecked(on);
}

/// On the capture page: waits for the analysis of the frame shown when it opened.
inline bool enter_capture(calui::CalibrationWizard& wizard) {
  if (!next_button(wizard)->isEnabled()) return false;
  next_button(wizard)->click();
  if (wizard.currentId() != calui::CalibrationWizard::kCapturePage) return false;
  return QTest::qWaitFor([&] { return wizard.analysedFrames() >= 1; }, 10000);
}

}  // namespace lapsurgie::gui_test
