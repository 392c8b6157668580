#include "gl_video_renderer.hpp"

#include <QImage>
#include <QOpenGLContext>
#include <QOpenGLShaderProgram>

namespace lapsurgie::ui::video::detail {

namespace {

namespace dv = devices::video;

constexpr const char* kVertexShader = R"(
uniform vec4 uv_rect;  // the part of the image drawn: x, y, width, height in 0..1, row 0 at the top
out vec2 image_uv;
void main() {
  // A quad from the vertex number: no vertex buffer needed.
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  image_uv = uv_rect.xy + vec2(corner.x, 1.0 - corner.y) * uv_rect.zw;  // image row 0 at the top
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
uniform int packed_format;  // 0: I420 planes, 1: BGRx, 2: premultiplied RGBA (the overlay)
void main() {
  if (packed_format == 1) {
    colour = vec4(texture(packed_image, image_uv).bgr, 1.0);  // bytes B, G, R, x
    return;
  }
  if (packed_format == 2) {
    colour = texture(packed_image, image_uv);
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

constexpr int kPackedImageUnit = 3;  // also the overlay's

}  // namespace

QSurfaceFormat video_surface_format() {
  QSurfaceFormat format = QSurfaceFormat::defaultFormat();
  format.setSwapInterval(0);
  format.setAlphaBufferSize(0);
  format.setDepthBufferSize(0);
  format.setStencilBufferSize(0);
  return format;
}

std::shared_ptr<GlVideoRenderer> GlVideoRenderer::shared() {
  static std::weak_ptr<GlVideoRenderer> current;  // GUI thread only
  std::shared_ptr<GlVideoRenderer> renderer = current.lock();
  if (!renderer) {
    renderer = std::make_shared<GlVideoRenderer>();
    current = renderer;
  }
  return renderer;
}

GlVideoRenderer::GlVideoRenderer() {
  offscreen_.setFormat(video_surface_format());
  offscreen_.create();
}

GlVideoRenderer::~GlVideoRenderer() {
  if (!context_ || !context_->isValid() || !context_->makeCurrent(&offscreen_)) return;
  for (auto& eye : eyes_) {
    for (Texture& texture : eye) glDeleteTextures(1, &texture.id);
  }
  program_.reset();
  context_->doneCurrent();
}

bool GlVideoRenderer::create() {
  created_ = true;
  context_ = std::make_unique<QOpenGLContext>();
  context_->setFormat(video_surface_format());
  if (!context_->create() || !context_->makeCurrent(&offscreen_)) {
    failure_ = QObject::tr("No OpenGL context for the video: it cannot be shown.");
    qWarning("%s", qPrintable(failure_));
    return false;
  }
  initializeOpenGLFunctions();
  const QByteArray prefix = context_->isOpenGLES() ? QByteArrayLiteral("#version 300 es\nprecision highp float;\n")
                                                   : QByteArrayLiteral("#version 330 core\n");
  auto program = std::make_unique<QOpenGLShaderProgram>();
  // A program linked without its fragment shader would draw garbage: each step must succeed.
  const bool built = program->addShaderFromSourceCode(QOpenGLShader::Vertex, prefix + kVertexShader) &&
                     program->addShaderFromSourceCode(QOpenGLShader::Fragment, prefix + kFragmentShader) &&
                     program->link();
  if (!built) {
    failure_ = QObject::tr("The video shader does not build on this OpenGL: %1").arg(program->log());
    qWarning("%s", qPrintable(failure_));
    context_->doneCurrent();
    return true;  // the windows show the message
  }
  program_ = std::move(program);
  program_->bind();
  const char* names[plane_count] = {"y_plane", "u_plane", "v_plane", "packed_image"};
  for (int plane = 0; plane < plane_count; ++plane) program_->setUniformValue(names[plane], plane);
  program_->release();
  for (auto& eye : eyes_) {
    for (Texture& texture : eye) texture.id = new_texture(GL_LINEAR);
  }
  context_->doneCurrent();
  return true;
}

GLuint GlVideoRenderer::new_texture(GLint filter) {
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  return id;
}

std::unique_ptr<QOpenGLContext> GlVideoRenderer::new_window_context() {
  if (!created_) create();
  if (!context_ || !context_->isValid()) return nullptr;
  auto context = std::make_unique<QOpenGLContext>();
  context->setFormat(video_surface_format());
  context->setShareContext(context_.get());
  if (!context->create() || !context->shareContext()) {
    qWarning("The video window's OpenGL context could not be created in the video's share group.");
    return nullptr;
  }
  return context;
}

bool GlVideoRenderer::begin(QOpenGLContext& context, QSurface* surface, QSize pixels, GLuint& vertex_array) {
  if (!make_current(context, surface, pixels, vertex_array)) return false;
  glClear(GL_COLOR_BUFFER_BIT);
  return true;
}

bool GlVideoRenderer::begin_around(QOpenGLContext& context, QSurface* surface, QSize pixels, GLuint& vertex_array,
                                   const QRect& left, const QRect& right) {
  if (!make_current(context, surface, pixels, vertex_array)) return false;
  if (left.y() != right.y() || left.height() != right.height() || left.right() >= right.left()) {
    glClear(GL_COLOR_BUFFER_BIT);  // not side by side in one band: everything
    return true;
  }
  const QRect frame(QPoint(0, 0), pixels);
  const QRect bars[] = {
      QRect(0, 0, pixels.width(), left.y()),                                // below the eyes (GL origin)
      QRect(0, left.bottom() + 1, pixels.width(), pixels.height()),         // above
      QRect(0, left.y(), left.x(), left.height()),                          // left of the left eye
      QRect(left.right() + 1, left.y(), right.x() - left.right() - 1, left.height()),  // between
      QRect(right.right() + 1, left.y(), pixels.width(), left.height()),    // right of the right eye
  };
  glEnable(GL_SCISSOR_TEST);
  for (const QRect& bar : bars) {
    const QRect clipped = bar.intersected(frame);
    if (clipped.isEmpty()) continue;
    glScissor(clipped.x(), clipped.y(), clipped.width(), clipped.height());
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glDisable(GL_SCISSOR_TEST);
  return true;
}

bool GlVideoRenderer::make_current(QOpenGLContext& context, QSurface* surface, QSize pixels, GLuint& vertex_array) {
  if (!context.makeCurrent(surface)) return false;
  glBindFramebuffer(GL_FRAMEBUFFER, context.defaultFramebufferObject());
  glViewport(0, 0, pixels.width(), pixels.height());
  glClearColor(0.0F, 0.0F, 0.0F, 1.0F);
  if (can_draw()) {
    if (vertex_array == 0) glGenVertexArrays(1, &vertex_array);  // not shared: one per context
    program_->bind();
    glBindVertexArray(vertex_array);
  }
  return true;
}

void GlVideoRenderer::end(QOpenGLContext& context, QSurface* surface) {
  if (can_draw()) {
    glBindVertexArray(0);
    program_->release();
  }
  context.swapBuffers(surface);
}

void GlVideoRenderer::upload_plane(Texture& texture, GLint internal_format, GLenum format, int bytes_per_pixel,
                                   const void* pixels, int width, int height, int stride) {
  glBindTexture(GL_TEXTURE_2D, texture.id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, stride / bytes_per_pixel);
  if (texture.width != width || texture.height != height) {
    glTexImage2D(GL_TEXTURE_2D, 0, internal_format, width, height, 0, format, GL_UNSIGNED_BYTE, pixels);
    texture.width = width;
    texture.height = height;
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, format, GL_UNSIGNED_BYTE, pixels);
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
}

void GlVideoRenderer::upload(const dv::StereoFrame& frame) {
  if (uploaded_ && frame.storage.get() == uploaded_storage_ && frame.sequence == uploaded_sequence_) return;
  for (int eye = 0; eye < 2; ++eye) {
    auto& planes = eyes_[static_cast<std::size_t>(eye)];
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

void GlVideoRenderer::draw_eye(const QRect& target, int eye, bool packed) {
  if (target.isEmpty()) return;
  glViewport(target.x(), target.y(), target.width(), target.height());
  program_->setUniformValue("packed_format", packed ? 1 : 0);
  program_->setUniformValue("uv_rect", QVector4D(0.0F, 0.0F, 1.0F, 1.0F));
  const auto& planes = eyes_[static_cast<std::size_t>(eye)];
  for (int plane = 0; plane < plane_count; ++plane) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + plane));
    glBindTexture(GL_TEXTURE_2D, planes[static_cast<std::size_t>(plane)].id);
  }
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

void GlVideoRenderer::upload_overlay(Texture& texture, const QImage& image, const std::vector<QRect>& runs) {
  if (texture.id == 0) texture.id = new_texture(GL_NEAREST);  // drawn 1:1, texel on pixel
  glBindTexture(GL_TEXTURE_2D, texture.id);
  if (texture.width != image.width() || texture.height != image.height()) {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width(), image.height(), 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    texture.width = image.width();
    texture.height = image.height();
  }
  // Only what is drawn is uploaded: the rest of the texture is never sampled.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(image.bytesPerLine() / 4));
  for (const QRect& run : runs) {
    glTexSubImage2D(GL_TEXTURE_2D, 0, run.x(), run.y(), run.width(), run.height(), GL_RGBA, GL_UNSIGNED_BYTE,
                    image.constScanLine(run.y()) + run.x() * 4);
  }
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
}

void GlVideoRenderer::draw_overlay(const Texture& texture, const std::vector<QRect>& runs) {
  if (runs.empty() || texture.width <= 0 || texture.height <= 0) return;
  const auto width = static_cast<float>(texture.width);
  const auto height = static_cast<float>(texture.height);
  program_->setUniformValue("packed_format", 2);
  glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + kPackedImageUnit));
  glBindTexture(GL_TEXTURE_2D, texture.id);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied
  for (const QRect& run : runs) {
    glViewport(run.x(), texture.height - run.y() - run.height(), run.width(), run.height());
    program_->setUniformValue("uv_rect", QVector4D(static_cast<float>(run.x()) / width,
                                                   static_cast<float>(run.y()) / height,
                                                   static_cast<float>(run.width()) / width,
                                                   static_cast<float>(run.height()) / height));
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glDisable(GL_BLEND);
}

void GlVideoRenderer::release(QOpenGLContext& context, Texture& texture, GLuint& vertex_array) {
  if (!context.isValid() || !context.makeCurrent(&offscreen_)) return;
  if (texture.id != 0) glDeleteTextures(1, &texture.id);
  if (vertex_array != 0) glDeleteVertexArrays(1, &vertex_array);
  texture = Texture{};
  vertex_array = 0;
  context.doneCurrent();
}

}  // namespace lapsurgie::ui::video::detail
