#pragma once
// The OpenGL backend's drawing: a native window of its own (a QWindow drawn
// with the shared GlVideoRenderer, embedded in the view by
// QWidget::createWindowContainer). A QOpenGLWidget would make Qt composite
// the whole top-level window through OpenGL on every update (the main
// window uploaded and blended again at 60 Hz, which costs more than a frame
// on a software rasteriser); this window alone is drawn by OpenGL and the
// rest of the top-level stays raster.
//
// The overlay (the HUD) is painted with QPainter into an image only when it
// changed, and blended over the video only in the tiles it covers. Drawing
// happens at the next turn of the event loop after a change; a frame counts
// as presented once the buffers were swapped.

#include <QImage>
#include <QString>
#include <QWindow>
#include <memory>
#include <vector>

#include "gl_video_renderer.hpp"
#include "lapsurgie/video/sbs_layout.hpp"

namespace lapsurgie::ui::video {
class StereoView;
}

namespace lapsurgie::ui::video::detail {

class GlStereoWindow : public QWindow {
 public:
  explicit GlStereoWindow(StereoView& view);
  ~GlStereoWindow() override;
  GlStereoWindow(const GlStereoWindow&) = delete;
  GlStereoWindow& operator=(const GlStereoWindow&) = delete;

  /// Draws at the next turn of the event loop (requests coalesce);
  /// overlay_changed: paints the overlay image again first.
  void schedule(bool overlay_changed);

 protected:
  void exposeEvent(QExposeEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  bool begin(const QRect* left, const QRect* right);
  void render();
  void update_overlay(const lapsurgie::video::SbsLayout& layout, const QString& message);
  void paint_failure();
  /// A layout rectangle (window pixels, origin top-left) in framebuffer pixels (origin bottom-left).
  [[nodiscard]] QRect to_framebuffer(const lapsurgie::video::PixelRect& rect) const;
  [[nodiscard]] QSize pixel_size() const;

  StereoView& view_;
  std::shared_ptr<GlVideoRenderer> renderer_;  ///< from the first draw
  std::unique_ptr<QOpenGLContext> context_;    ///< this window's, in the renderer's share group
  bool context_failed_ = false;                ///< tried once: no OpenGL for this window
  GLuint vertex_array_ = 0;
  bool render_posted_ = false;

  // The overlay as last painted, and the rectangles it covers.
  GlVideoRenderer::Texture overlay_texture_;
  QImage overlay_;
  bool overlay_dirty_ = true;
  lapsurgie::video::SbsLayout overlay_layout_;
  QString overlay_message_;
  std::vector<QRect> overlay_runs_;
};

}  // namespace lapsurgie::ui::video::detail
