#pragma once
// The wizards' input seam: one camera image (grey for detection, a QImage
// to show) with its steady time stamp and, for the registration, where the
// robot says the instrument tip was at that time. The console feeds it from
// the video (VideoFeedFrameSource) and the robot state; tests push frames
// by hand. GUI thread only.

#include <QImage>
#include <QObject>
#include <QString>
#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "lapsurgie/calibration/image.hpp"

namespace lapsurgie::ui::calibration {

/// Where the instrument tip carrying the registration target is now.
struct TipSample {
  std::optional<Eigen::Isometry3d> base_T_tip;  ///< nullopt: no measured pose (robot not connected)
  bool still = false;                           ///< the tool has not moved for a while (the caller decides)
};

struct CalibrationFrame {
  lapsurgie::calibration::GrayImage gray;  ///< what detection sees (the Y plane / left eye)
  QImage display;                          ///< what the wizard shows (may be made from `gray`)
  std::int64_t steady_ns = 0;              ///< when it was taken (CLOCK_MONOTONIC)
  TipSample tip;                           ///< for the registration; ignored by the others
};
using CalibrationFramePtr = std::shared_ptr<const CalibrationFrame>;

/// A display image made from the grey one (a deep copy).
QImage display_image_of(const lapsurgie::calibration::GrayImage& gray);

/// A frame from a grey image: the display image made from it.
CalibrationFramePtr make_calibration_frame(lapsurgie::calibration::GrayImage gray, std::int64_t steady_ns,
                                           TipSample tip = {});

/// The frames a wizard calibrates from. Subclass it (VideoFeedFrameSource)
/// or call push() directly.
class CalibrationFrameSource : public QObject {
  Q_OBJECT

 public:
  explicit CalibrationFrameSource(QObject* parent = nullptr);

  /// For people: "simulator, UDP 5600 — left eye".
  [[nodiscard]] QString label() const { return label_; }
  void setLabel(const QString& label) { label_ = label; }
  /// The newest frame pushed (nullptr before the first).
  [[nodiscard]] const CalibrationFramePtr& latest() const { return latest_; }

 public slots:
  /// A frame: kept as latest() and emitted. A null or empty frame is ignored.
  void push(lapsurgie::ui::calibration::CalibrationFramePtr frame);

 signals:
  void frameArrived(const lapsurgie::ui::calibration::CalibrationFramePtr& frame);

 private:
  QString label_;
  CalibrationFramePtr latest_;
};

}  // namespace lapsurgie::ui::calibration

Q_DECLARE_METATYPE(lapsurgie::ui::calibration::CalibrationFramePtr)
