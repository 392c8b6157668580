#pragma once
// Drawing what calibration found or computed over a camera image, in image
// pixels: detected markers and corners, points and axes projected through
// the lens model (core's project_points).

#include <QColor>
#include <QPainter>
#include <QString>
#include <vector>

#include <Eigen/Geometry>

#include "lapsurgie/calibration/detection.hpp"
#include "lapsurgie/calibration/image.hpp"

namespace lapsurgie::ui::calibration::detail {

inline const QColor kDetectedColour{0, 230, 0};
inline const QColor kComputedColour{255, 40, 200};
inline const QColor kNominalColour{255, 200, 0};

/// Markers as outlines with their ids, ChArUco corners as small squares.
void paint_detection(QPainter& painter, const lapsurgie::calibration::Detection& detection);

/// A frame's x (red), y (green), z (blue) axes of `length` m at cam_T_frame.
void paint_axes(QPainter& painter, const lapsurgie::calibration::CameraIntrinsics& camera,
                const Eigen::Isometry3d& cam_T_frame, double length, const QString& label);

/// Points in the camera frame as circles of `radius_px` with labels ("" for none).
void paint_points(QPainter& painter, const lapsurgie::calibration::CameraIntrinsics& camera,
                  const std::vector<Eigen::Vector3d>& cam_p, const std::vector<QString>& labels,
                  const QColor& colour, double radius_px);

/// Points in the camera frame as crosses of `size_px` (reprojected corners).
void paint_crosses(QPainter& painter, const lapsurgie::calibration::CameraIntrinsics& camera,
                   const std::vector<Eigen::Vector3d>& cam_p, const QColor& colour, double size_px);

/// A line of text at the image's top left, on a dark band.
void paint_caption(QPainter& painter, const QString& text, int image_width);

}  // namespace lapsurgie::ui::calibration::detail
