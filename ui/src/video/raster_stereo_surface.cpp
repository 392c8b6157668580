// The raster backend: BGRx eyes wrapped as QImage (no copy) and scaled by
// QPainter into their rectangles.
#include <QImage>
#include <QPainter>
#include <QPaintEvent>

#include "stereo_surfaces.hpp"

namespace lapsurgie::ui::video::detail {

namespace {

namespace dv = devices::video;

QImage wrap(const dv::PackedView& eye) {
  // Format_RGB32 is B, G, R, x in memory on little-endian machines; Qt's
  // readers ignore the x byte for it.
  return QImage(eye.data, eye.width, eye.height, eye.stride, QImage::Format_RGB32);
}

void paint_problem(QPainter& painter, const QRect& area, const QString& problem) {
  painter.setPen(Qt::white);
  QFont font = painter.font();
  font.setPixelSize(std::max(12, area.height() / 30));
  painter.setFont(font);
  painter.drawText(area.adjusted(20, 20, -20, -20), Qt::AlignCenter | Qt::TextWordWrap, problem);
}

class RasterStereoSurface : public QWidget, public StereoSurface {
 public:
  explicit RasterStereoSurface(StereoView& view) : QWidget(&view), view_(view) {
    setAttribute(Qt::WA_OpaquePaintEvent);
  }

  QWidget* widget() override { return this; }
  void frameChanged() override { update(); }
  void overlayChanged() override { update(); }

 protected:
  void paintEvent(QPaintEvent* /*event*/) override {
    QPainter painter(this);
    painter.fillRect(rect(), Qt::black);
    const lapsurgie::video::SbsLayout layout = view_.currentLayout();
    const auto& frame = view_.frame();
    const bool drawable = frame && view_.problem().isEmpty();
    if (drawable) {
      painter.setRenderHint(QPainter::SmoothPixmapTransform);
      painter.drawImage(to_qrect(layout.left), wrap(frame->left_packed));
      painter.drawImage(to_qrect(layout.right), wrap(frame->right_packed));
    } else if (frame) {
      paint_problem(painter, rect(), view_.problem());
    }
    if (view_.overlay()) {
      painter.save();
      view_.overlay()(painter, layout);
      painter.restore();
    }
    painter.end();
    if (drawable) view_.notePresented(*frame);
  }

 private:
  StereoView& view_;
};

}  // namespace

StereoSurface* make_raster_surface(StereoView& view) { return new RasterStereoSurface(view); }

}  // namespace lapsurgie::ui::video::detail
