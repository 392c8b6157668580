// The OpenGL backend: each eye's I420 planes go to three GL_R8 textures
// (rows of any stride via GL_UNPACK_ROW_LENGTH) and a fragment shader turns
// BT.709 limited-range YUV into RGB, so the GUI thread never converts
// colours. BGRx frames go to one RGBA8 texture, swizzled in the shader. The
// HUD is painted with QPainter over the video; the frame counts as presented
// when the widget's frame was swapped to the screen.
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWidget>
#include <QPainter>
#include <QSurfaceFormat>
#include <array>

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

namespace dv = devices::video;

constexpr const char* kVertexShader = R"(
out vec2 image_uv;
void main() {
  // A quad from the vertex number: no vertex buffer needed.
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  image_uv = vec2(corner.x, 1.0 - corner.y);  // image row 0 at the top
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(
in vec2 image_uv;
out vec4 colour;
uniform sampler2D y_plane;
uniform sampler2D u_plane;
uniform sampler2D v_plane;
uniform sampler2D packed_image;
uniform int packed_format;
void main() {
  if (packed_format == 1) {
    colour = vec4(texture(packed_image, image_uv).bgr, 1.0);  // bytes B, G, R, x
    return;
  }
  // BT.709, limited range: Y 16..235, Cb/Cr 16..240 around 128.
  float y = (texture(y_plane, image_uv).r - 16.0 / 255.0) * (255.0 / 219.0);
  float cb = (texture(u_plane, image_uv).r - 128.0 / 255.0) * (255.0 / 224.0);
  float cr = (texture(v_plane, image_uv).r - 128.0 / 255.0) * (255.0 / 224.0);
  vec3 rgb = vec3(y + 1.5748 * cr, y - 0.1873 * cb - 0.4681 * cr, y + 1.8556 * cb);
  colour = vec4(clamp(rgb, 0.0, 1.0), 1.0);
}
)";

struct PlaneTexture {
  GLuint id = 0;
  int width = 0;
  int height = 0;
};

class GlStereoSurface : public QOpenGLWidget, protected QOpenGLExtraFunctions {
 public:
  explicit GlStereoSurface(StereoView& view) : QOpenGLWidget(&view), view_(view) {
    connect(this, &QOpenGLWidget::frameSwapped, this, [this] {
      if (drawn_) view_.notePresented(*drawn_);
    });
  }

  ~GlStereoSurface() override {
    if (!initialized_) return;
    makeCurrent();
    for (auto& eye : textures_) {
      for (PlaneTexture& plane : eye) glDeleteTextures(1, &plane.id);
    }
    vao_.destroy();
    program_.reset();
    doneCurrent();
  }

 protected:
  void initializeGL() override {
    initializeOpenGLFunctions();
    const bool es = context()->isOpenGLES();
    const QByteArray prefix = es ? QByteArrayLiteral("#version 300 es\nprecision highp float;\n")
                                 : QByteArrayLiteral("#version 330 core\n");
    program_ = std::make_unique<QOpenGLShaderProgram>();
    // A program linked without its fragment shader would draw garbage: each step must succeed.
    const bool built = program_->addShaderFromSourceCode(QOpenGLShader::Vertex, prefix + kVertexShader) &&
                       program_->addShaderFromSourceCode(QOpenGLShader::Fragment, prefix + kFragmentShader) &&
                       program_->link();
    if (!built) {
      failure_ = tr("The video shader does not build on this OpenGL: %1").arg(program_->log());
      qWarning("%s", qPrintable(failure_));
    }
    vao_.create();
    for (auto& eye : textures_) {
      for (PlaneTexture& plane : eye) {
        glGenTextures(1, &plane.id);
        glBindTexture(GL_TEXTURE_2D, plane.id);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      }
    }
    initialized_ = true;
  }

  void paintGL() override {
    const lapsurgie::video::SbsLayout layout = view_.currentLayout();
    const auto& frame = view_.frame();
    const bool drawable = frame && view_.problem().isEmpty() && failure_.isEmpty();
    QPainter painter(this);
    painter.beginNativePainting();
    glClearColor(0.0F, 0.0F, 0.0F, 1.0F);
    glClear(GL_COLOR_BUFFER_BIT);
    if (drawable) {
      if (!uploaded_ || !same_frame(*frame, uploaded_storage_, uploaded_sequence_)) upload(*frame);
      draw_eye(layout.left, 0, frame->format);
      draw_eye(layout.right, 1, frame->format);
    }
    painter.endNativePainting();
    if (!drawable && (frame || !failure_.isEmpty())) {
      painter.setPen(Qt::white);
      painter.drawText(rect().adjusted(20, 20, -20, -20), Qt::AlignCenter | Qt::TextWordWrap,
                       failure_.isEmpty() ? view_.problem() : failure_);
    }
    if (view_.overlay()) view_.overlay()(painter, layout);
    painter.end();
    if (drawable) {
      drawn_ = *frame;
    } else {
      drawn_.reset();
    }
  }

 private:
  enum Plane { y_plane, u_plane, v_plane, packed_plane, plane_count };

  void upload_plane(PlaneTexture& plane, GLint internal_format, GLenum format, int bytes_per_pixel,
                    const std::uint8_t* pixels, int width, int height, int stride) {
    glBindTexture(GL_TEXTURE_2D, plane.id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, stride / bytes_per_pixel);
    if (plane.width != width || plane.height != height) {
      glTexImage2D(GL_TEXTURE_2D, 0, internal_format, width, height, 0, format, GL_UNSIGNED_BYTE, pixels);
      plane.width = width;
      plane.height = height;
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, format, GL_UNSIGNED_BYTE, pixels);
    }
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  }

  void upload(const dv::StereoFrame& frame) {
    for (int eye = 0; eye < 2; ++eye) {
      auto& planes = textures_[static_cast<std::size_t>(eye)];
      if (frame.format == dv::PixelFormat::i420) {
        const lapsurgie::video::ConstI420View& image = eye == 0 ? frame.left_i420 : frame.right_i420;
        const int chroma_width = (image.width + 1) / 2;
        const int chroma_height = (image.height + 1) / 2;
        upload_plane(planes[y_plane], GL_R8, GL_RED, 1, image.y, image.width, image.height, image.y_stride);
        upload_plane(planes[u_plane], GL_R8, GL_RED, 1, image.u, chroma_width, chroma_height, image.u_stride);
        upload_plane(planes[v_plane], GL_R8, GL_RED, 1, image.v, chroma_width, chroma_height, image.v_stride);
      } else {
        const dv::PackedView& image = eye == 0 ? frame.left_packed : frame.right_packed;
        upload_plane(planes[packed_plane], GL_RGBA8, GL_RGBA, 4, image.data, image.width, image.height, image.stride);
      }
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    uploaded_ = true;
    uploaded_storage_ = frame.storage.get();
    uploaded_sequence_ = frame.sequence;
  }

  void draw_eye(const lapsurgie::video::PixelRect& rect, int eye, dv::PixelFormat format) {
    if (rect.width <= 0 || rect.height <= 0) return;
    // Layout in widget pixels, origin top-left; the viewport in framebuffer
    // pixels, origin bottom-left.
    const qreal ratio = devicePixelRatioF();
    const int x = qRound(rect.x * ratio);
    const int width = qRound(rect.width * ratio);
    const int height = qRound(rect.height * ratio);
    const int y = qRound(this->height() * ratio) - qRound(rect.y * ratio) - height;
    glViewport(x, y, width, height);
    auto& planes = textures_[static_cast<std::size_t>(eye)];
    program_->bind();
    const bool packed = format == dv::PixelFormat::bgrx;
    program_->setUniformValue("packed_format", packed ? 1 : 0);
    const char* names[plane_count] = {"y_plane", "u_plane", "v_plane", "packed_image"};
    for (int plane = 0; plane < plane_count; ++plane) {
      glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + plane));
      glBindTexture(GL_TEXTURE_2D, planes[static_cast<std::size_t>(plane)].id);
      program_->setUniformValue(names[plane], plane);
    }
    vao_.bind();
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    vao_.release();
    for (int plane = plane_count - 1; plane >= 0; --plane) {
      glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + plane));
      glBindTexture(GL_TEXTURE_2D, 0);
    }
    program_->release();
  }

  StereoView& view_;
  bool initialized_ = false;
  QString failure_;
  std::unique_ptr<QOpenGLShaderProgram> program_;
  QOpenGLVertexArrayObject vao_;
  std::array<std::array<PlaneTexture, plane_count>, 2> textures_{};
  bool uploaded_ = false;
  const void* uploaded_storage_ = nullptr;
  std::uint64_t uploaded_sequence_ = 0;
  std::optional<dv::StereoFrame> drawn_;
};

}  // namespace

QWidget* make_gl_surface(StereoView& view) { return new GlStereoSurface(view); }

}  // namespace detail
}  // namespace lapsurgie::ui::video
