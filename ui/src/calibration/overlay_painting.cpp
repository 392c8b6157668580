#include "overlay_painting.hpp"

#include <QFont>
#include <QPen>
#include <QPolygonF>
#include <algorithm>
#include <array>
#include <cmath>

namespace lapsurgie::ui::calibration::detail {
namespace {

namespace cal = lapsurgie::calibration;

QPen cosmetic_pen(const QColor& colour, double width = 2.0) {
  QPen pen(colour, width);
  pen.setCosmetic(true);
  return pen;
}

bool finite(const Eigen::Vector2d& pixel) { return std::isfinite(pixel.x()) && std::isfinite(pixel.y()); }

QPointF point_of(const Eigen::Vector2d& pixel) { return {pixel.x(), pixel.y()}; }

void set_label_font(QPainter& painter, double pixel_size) {
  QFont font = painter.font();
  font.setPixelSize(std::max(8, static_cast<int>(std::lround(pixel_size))));
  painter.setFont(font);
}

}  // namespace

void paint_detection(QPainter& painter, const cal::Detection& detection) {
  painter.save();
  painter.setPen(cosmetic_pen(kDetectedColour));
  painter.setBrush(Qt::NoBrush);
  for (const cal::DetectedMarker& marker : detection.markers) {
    QPolygonF outline;
    for (const Eigen::Vector2d& corner : marker.corners_px) outline << point_of(corner);
    painter.drawPolygon(outline);
    // The first corner marked, so a rotated marker shows.
    painter.drawEllipse(point_of(marker.corners_px[0]), 2.0, 2.0);
    const double edge = (marker.corners_px[1] - marker.corners_px[0]).norm();
    set_label_font(painter, std::clamp(edge / 3.0, 8.0, 24.0));
    painter.drawText(outline.boundingRect(), Qt::AlignCenter, QString::number(marker.id));
  }
  painter.setPen(cosmetic_pen(QColor(255, 60, 60), 1.5));
  for (const cal::DetectedCorner& corner : detection.corners) {
    painter.drawRect(QRectF(corner.pixel.x() - 2.5, corner.pixel.y() - 2.5, 5.0, 5.0));
  }
  painter.restore();
}

void paint_axes(QPainter& painter, const cal::CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_frame,
                double length, const QString& label) {
  const std::vector<Eigen::Vector3d> cam_p{cam_T_frame * Eigen::Vector3d::Zero(),
                                           cam_T_frame * Eigen::Vector3d(length, 0, 0),
                                           cam_T_frame * Eigen::Vector3d(0, length, 0),
                                           cam_T_frame * Eigen::Vector3d(0, 0, length)};
  const std::vector<Eigen::Vector2d> pixels = cal::project_points(camera, cam_p);
  if (pixels.size() != 4 || !finite(pixels[0])) return;
  const std::array<QColor, 3> colours{QColor(255, 40, 40), QColor(40, 230, 40), QColor(60, 120, 255)};
  painter.save();
  for (std::size_t axis = 0; axis < 3; ++axis) {
    if (!finite(pixels[axis + 1])) continue;
    painter.setPen(cosmetic_pen(colours[axis], 3.0));
    painter.drawLine(point_of(pixels[0]), point_of(pixels[axis + 1]));
  }
  if (!label.isEmpty()) {
    painter.setPen(cosmetic_pen(Qt::white));
    set_label_font(painter, std::max(10.0, camera.width / 60.0));
    painter.drawText(point_of(pixels[0]) + QPointF(6, -6), label);
  }
  painter.restore();
}

void paint_points(QPainter& painter, const cal::CameraIntrinsics& camera, const std::vector<Eigen::Vector3d>& cam_p,
                  const std::vector<QString>& labels, const QColor& colour, double radius_px) {
  const std::vector<Eigen::Vector2d> pixels = cal::project_points(camera, cam_p);
  painter.save();
  painter.setPen(cosmetic_pen(colour, 2.5));
  painter.setBrush(Qt::NoBrush);
  set_label_font(painter, std::max(10.0, camera.width / 60.0));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (!finite(pixels[i])) continue;
    const QPointF centre = point_of(pixels[i]);
    painter.drawEllipse(centre, radius_px, radius_px);
    painter.drawLine(centre - QPointF(radius_px / 2, 0), centre + QPointF(radius_px / 2, 0));
    painter.drawLine(centre - QPointF(0, radius_px / 2), centre + QPointF(0, radius_px / 2));
    if (i < labels.size() && !labels[i].isEmpty()) {
      painter.drawText(centre + QPointF(radius_px + 3, -radius_px), labels[i]);
    }
  }
  painter.restore();
}

void paint_crosses(QPainter& painter, const cal::CameraIntrinsics& camera, const std::vector<Eigen::Vector3d>& cam_p,
                   const QColor& colour, double size_px) {
  const std::vector<Eigen::Vector2d> pixels = cal::project_points(camera, cam_p);
  painter.save();
  painter.setPen(cosmetic_pen(colour, 1.5));
  const double h = size_px / 2.0;
  for (const Eigen::Vector2d& pixel : pixels) {
    if (!finite(pixel)) continue;
    const QPointF c = point_of(pixel);
    painter.drawLine(c + QPointF(-h, -h), c + QPointF(h, h));
    painter.drawLine(c + QPointF(-h, h), c + QPointF(h, -h));
  }
  painter.restore();
}

void paint_caption(QPainter& painter, const QString& text, int image_width) {
  painter.save();
  const double size = std::max(10.0, image_width / 55.0);
  set_label_font(painter, size);
  const QRectF band(0, 0, image_width, size * 1.8);
  painter.fillRect(band, QColor(0, 0, 0, 160));
  painter.setPen(Qt::white);
  painter.drawText(band.adjusted(size / 2, 0, 0, 0), Qt::AlignVCenter | Qt::AlignLeft, text);
  painter.restore();
}

}  // namespace lapsurgie::ui::calibration::detail
