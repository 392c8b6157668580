#include "gl_stereo_window.hpp"

#include <QExposeEvent>
#include <QOpenGLContext>
#include <QOpenGLPaintDevice>
#include <QPainter>
#include <algorithm>
#include <utility>

#include "stereo_surfaces.hpp"

namespace lapsurgie::ui::video::detail {

namespace {

constexpr int kOverlayTile = 32;  // px: the overlay is blended only in the tiles it covers

/// The rectangles (image pixels, top-left origin) of the kOverlayTile tiles
/// where `image` is not fully transparent, merged into horizontal runs and
/// runs of equal columns stacked. Premultiplied: transparent is all-zero.
std::vector<QRect> covered_runs(const QImage& image) {
  const int width = image.width();
  const int columns = (width + kOverlayTile - 1) / kOverlayTile;
  std::vector<QRect> runs;
  std::vector<char> covered(static_cast<std::size_t>(columns));
  for (int top = 0; top < image.height(); top += kOverlayTile) {
    const int bottom = std::min(top + kOverlayTile, image.height());
    std::fill(covered.begin(), covered.end(), 0);
    for (int y = top; y < bottom; ++y) {
      const auto* row = reinterpret_cast<const quint32*>(image.constScanLine(y));
      for (int column = 0; column < columns; ++column) {
        char& seen = covered[static_cast<std::size_t>(column)];
        if (seen != 0) continue;
        quint32 any = 0;
        for (int x = column * kOverlayTile; x < std::min(width, (column + 1) * kOverlayTile); ++x) any |= row[x];
        seen = any != 0 ? 1 : 0;
      }
    }
    for (int column = 0; column < columns;) {
      if (covered[static_cast<std::size_t>(column)] == 0) {
        ++column;
        continue;
      }
      int end = column;
      while (end < columns && covered[static_cast<std::size_t>(end)] != 0) ++end;
      const QRect run(column * kOverlayTile, top, std::min(width, end * kOverlayTile) - column * kOverlayTile,
                      bottom - top);
      const auto above = std::find_if(runs.begin(), runs.end(), [&](const QRect& r) {
        return r.left() == run.left() && r.width() == run.width() && r.bottom() + 1 == top;
      });
      if (above != runs.end()) {
        above->setBottom(bottom - 1);
      } else {
        runs.push_back(run);
      }
      column = end;
    }
  }
  return runs;
}

}  // namespace

GlStereoWindow::GlStereoWindow(StereoView& view) : view_(view) {
  setSurfaceType(QSurface::OpenGLSurface);
  setFormat(video_surface_format());
  // The video takes no input: clicks and keys go to the widgets around it.
  setFlag(Qt::WindowTransparentForInput);
}

GlStereoWindow::~GlStereoWindow() {
  if (renderer_ && context_) renderer_->release(*context_, overlay_texture_, vertex_array_);
}

void GlStereoWindow::schedule(bool overlay_changed) {
  overlay_dirty_ = overlay_dirty_ || overlay_changed;
  if (std::exchange(render_posted_, true)) return;
  QMetaObject::invokeMethod(this, &GlStereoWindow::render, Qt::QueuedConnection);
}

void GlStereoWindow::exposeEvent(QExposeEvent* /*event*/) {
  if (isExposed()) schedule(false);
}

void GlStereoWindow::resizeEvent(QResizeEvent* /*event*/) { schedule(false); }

QSize GlStereoWindow::pixel_size() const {
  const qreal ratio = devicePixelRatio();
  return {qRound(width() * ratio), qRound(height() * ratio)};
}

QRect GlStereoWindow::to_framebuffer(const lapsurgie::video::PixelRect& rect) const {
  const qreal ratio = devicePixelRatio();
  const int x = qRound(rect.x * ratio);
  const int width = qRound(rect.width * ratio);
  const int height = qRound(rect.height * ratio);
  return {x, pixel_size().height() - qRound(rect.y * ratio) - height, width, height};
}

bool GlStereoWindow::begin(const QRect* left, const QRect* right) {
  if (!renderer_) renderer_ = GlVideoRenderer::shared();
  if (!context_ && !context_failed_) {
    context_ = renderer_->new_window_context();
    context_failed_ = !context_;
  }
  if (!context_) return false;
  if (left && right && renderer_->can_draw()) {
    return renderer_->begin_around(*context_, this, pixel_size(), vertex_array_, *left, *right);
  }
  return renderer_->begin(*context_, this, pixel_size(), vertex_array_);
}

void GlStereoWindow::render() {
  render_posted_ = false;
  if (!isExposed()) return;
  const lapsurgie::video::SbsLayout layout = view_.currentLayout();
  const auto& frame = view_.frame();
  const QString message = frame ? view_.problem() : QString();
  const bool drawable = frame && message.isEmpty();
  const QRect left = to_framebuffer(layout.left);
  const QRect right = to_framebuffer(layout.right);
  if (!begin(drawable ? &left : nullptr, drawable ? &right : nullptr)) return;
  if (!renderer_->can_draw()) {
    paint_failure();
    renderer_->end(*context_, this);
    return;
  }
  if (drawable) {
    renderer_->upload(*frame);
    const bool packed = frame->format == devices::video::PixelFormat::bgrx;
    renderer_->draw_eye(left, 0, packed);
    renderer_->draw_eye(right, 1, packed);
  }
  update_overlay(layout, message);
  renderer_->draw_overlay(overlay_texture_, overlay_runs_);
  renderer_->end(*context_, this);
  if (drawable) view_.notePresented(*frame);
}

void GlStereoWindow::update_overlay(const lapsurgie::video::SbsLayout& layout, const QString& message) {
  const QSize pixels = pixel_size();
  if (!overlay_dirty_ && overlay_.size() == pixels && same_layout(layout, overlay_layout_) &&
      message == overlay_message_) {
    return;
  }
  overlay_dirty_ = false;
  overlay_layout_ = layout;
  overlay_message_ = message;
  if (overlay_.size() != pixels) overlay_ = QImage(pixels, QImage::Format_RGBA8888_Premultiplied);
  overlay_.setDevicePixelRatio(devicePixelRatio());
  overlay_.fill(Qt::transparent);
  {
    QPainter painter(&overlay_);
    if (!message.isEmpty()) {
      painter.setPen(Qt::white);
      painter.drawText(QRect(QPoint(0, 0), size()).adjusted(20, 20, -20, -20), Qt::AlignCenter | Qt::TextWordWrap,
                       message);
    }
    if (view_.overlay()) view_.overlay()(painter, layout);
  }
  overlay_runs_ = covered_runs(overlay_);
  renderer_->upload_overlay(overlay_texture_, overlay_, overlay_runs_);
}

void GlStereoWindow::paint_failure() {
  QOpenGLPaintDevice device(pixel_size());
  device.setDevicePixelRatio(devicePixelRatio());
  QPainter painter(&device);
  painter.setPen(Qt::white);
  painter.drawText(QRect(QPoint(0, 0), size()).adjusted(20, 20, -20, -20), Qt::AlignCenter | Qt::TextWordWrap,
                   renderer_->failure());
}

}  // namespace lapsurgie::ui::video::detail
