// The OpenGL backend's widget: the view's child holding the GL window (see
// gl_stereo_window.hpp) in a window container.
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QVBoxLayout>

#include "gl_stereo_window.hpp"
#include "stereo_surfaces.hpp"

namespace lapsurgie::ui::video {

bool opengl_available() {
  static const bool available = [] {
    QOffscreenSurface surface;
    surface.create();
    QOpenGLContext context;
    if (!context.create() || !context.makeCurrent(&surface)) return false;
    const QSurfaceFormat format = context.format();
    const bool recent = format.majorVersion() >= 3;
    context.doneCurrent();
    return recent;
  }();
  return available;
}

namespace detail {

namespace {

class GlStereoSurface : public QWidget, public StereoSurface {
 public:
  explicit GlStereoSurface(StereoView& view) : QWidget(&view), window_(new GlStereoWindow(view)) {
    QWidget* container = QWidget::createWindowContainer(window_, this);  // owns the window
    container->setFocusPolicy(Qt::NoFocus);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(container);
  }

  QWidget* widget() override { return this; }
  void frameChanged() override { window_->schedule(false); }
  void overlayChanged() override { window_->schedule(true); }

 private:
  GlStereoWindow* window_;
};

}  // namespace

StereoSurface* make_gl_surface(StereoView& view) { return new GlStereoSurface(view); }

}  // namespace detail
}  // namespace lapsurgie::ui::video
