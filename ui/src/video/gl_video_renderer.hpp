#pragma once
// What the OpenGL video windows share: a context share group (each window
// has its own context in it: one context made current on two windows makes
// Mesa's software rasteriser reallocate its buffers at every switch), the
// YUV → RGB shader and the eyes' textures. A frame shown in the preview and
// the HMD window is uploaded once. GUI thread only.
//
// Each eye's I420 planes go to persistent GL_R8 textures (glTexSubImage2D
// once the size is known) and the fragment shader turns BT.709
// limited-range YUV into RGB, so the GUI thread never converts colours; BGRx
// frames go to an RGBA8 texture, swizzled in the shader.

#include <QOffscreenSurface>
#include <QOpenGLExtraFunctions>
#include <QRect>
#include <QString>
#include <QSurfaceFormat>
#include <array>
#include <memory>
#include <vector>

#include "lapsurgie/devices/video/stereo_frame.hpp"

class QOpenGLContext;
class QOpenGLShaderProgram;
class QSurface;

namespace lapsurgie::ui::video::detail {

/// The format of the video windows: no vsync wait in the GUI thread (two
/// windows would halve the rate), no alpha (the parent window's visual
/// depth), no depth or stencil buffer.
QSurfaceFormat video_surface_format();

class GlVideoRenderer : protected QOpenGLExtraFunctions {
 public:
  struct Texture {
    GLuint id = 0;
    int width = 0;
    int height = 0;
  };

  /// The renderer of this process, created with the first window that asks,
  /// gone with the last.
  static std::shared_ptr<GlVideoRenderer> shared();
  GlVideoRenderer();
  ~GlVideoRenderer();
  GlVideoRenderer(const GlVideoRenderer&) = delete;
  GlVideoRenderer& operator=(const GlVideoRenderer&) = delete;

  /// A window's context: the window owns it, the group shares the shader and
  /// textures. Null when there is no OpenGL here (failure() says why).
  std::unique_ptr<QOpenGLContext> new_window_context();
  /// Makes `context` current on `surface` and clears its framebuffer
  /// (pixels: its size in device pixels); `vertex_array` is the context's
  /// (created here at first). False when that fails.
  bool begin(QOpenGLContext& context, QSurface* surface, QSize pixels, GLuint& vertex_array);
  /// As begin, but clears only around the eyes (framebuffer pixels): they
  /// are drawn opaque, and clearing under them costs a software rasteriser
  /// a full-screen memset per frame.
  bool begin_around(QOpenGLContext& context, QSurface* surface, QSize pixels, GLuint& vertex_array,
                    const QRect& left, const QRect& right);
  /// Shows what was drawn on `surface`.
  void end(QOpenGLContext& context, QSurface* surface);
  /// Deletes a window's texture and vertex array (current on its own surface).
  void release(QOpenGLContext& context, Texture& texture, GLuint& vertex_array);
  /// "" when the video can be drawn; else why not (the windows show it).
  [[nodiscard]] const QString& failure() const { return failure_; }
  [[nodiscard]] bool can_draw() const { return program_ != nullptr && failure_.isEmpty(); }

  /// Uploads `frame` unless it is the one uploaded last.
  void upload(const devices::video::StereoFrame& frame);
  /// Draws one eye of the uploaded frame into `target` (framebuffer pixels, origin bottom-left).
  void draw_eye(const QRect& target, int eye, bool packed);

  /// Premultiplied RGBA overlays: a texture of `image`'s size holding the
  /// parts `runs` (image pixels, top-left origin), and blending it 1:1 there.
  void upload_overlay(Texture& texture, const QImage& image, const std::vector<QRect>& runs);
  void draw_overlay(const Texture& texture, const std::vector<QRect>& runs);

 private:
  enum Plane { y_plane, u_plane, v_plane, packed_plane, plane_count };
  bool create();
  GLuint new_texture(GLint filter);
  bool make_current(QOpenGLContext& context, QSurface* surface, QSize pixels, GLuint& vertex_array);
  void upload_plane(Texture& texture, GLint internal_format, GLenum format, int bytes_per_pixel, const void* pixels,
                    int width, int height, int stride);

  std::unique_ptr<QOpenGLContext> context_;  ///< the group's first context, never drawn with
  QOffscreenSurface offscreen_;  ///< for creating and deleting while no window is current
  std::unique_ptr<QOpenGLShaderProgram> program_;
  bool created_ = false;
  QString failure_;
  std::array<std::array<Texture, plane_count>, 2> eyes_{};
  bool uploaded_ = false;
  const void* uploaded_storage_ = nullptr;
  std::uint64_t uploaded_sequence_ = 0;
};

}  // namespace lapsurgie::ui::video::detail
