#pragma once
// The stereo picture: both eyes of the newest frame, each drawn into its
// side-by-side rectangle (video::sbs_layout for the widget's size), with an
// overlay (the HUD) painted on top. Two backends behind one widget:
//  - opengl: uploads I420 planes as three single-channel textures and converts
//    BT.709 limited-range YUV to RGB in a fragment shader (no CPU colour
//    conversion in the GUI thread); also takes BGRx frames. It draws in a
//    native child window of its own (QWindow + QOpenGLContext in a window
//    container), so the rest of the top-level window stays raster; the
//    overlay is painted into an image only when refresh() says it changed.
//  - raster: for displays without OpenGL; draws BGRx frames (the source
//    converts them in its streaming thread, SourceOptions.output = bgrx)
//    wrapped as QImage without copying. An I420 frame is refused with a
//    message (problem()), never converted here.

#include <QString>
#include <QWidget>
#include <functional>
#include <optional>

#include "lapsurgie/devices/video/stereo_frame.hpp"
#include "lapsurgie/video/sbs_layout.hpp"

class QPainter;

namespace lapsurgie::ui::video {

namespace detail {
class StereoSurface;
}

enum class ViewBackend { opengl, raster };

/// Whether this process can create an OpenGL (≥ 3.0, or ES ≥ 3.0) context
/// (QOpenGLContext::create on a QOffscreenSurface). Checked once, then cached.
/// False under the offscreen platform.
[[nodiscard]] bool opengl_available();
/// opengl when available, else raster.
[[nodiscard]] ViewBackend preferred_view_backend();
/// The pixel format to ask the source for (SourceOptions.output) for views of
/// this backend: i420 for opengl, bgrx for raster.
[[nodiscard]] devices::video::PixelFormat source_format_for(ViewBackend backend);

/// Paints over the video after both eyes, in widget (logical) pixels.
using StereoOverlay = std::function<void(QPainter& painter, const lapsurgie::video::SbsLayout& layout)>;

class StereoView : public QWidget {
  Q_OBJECT

 public:
  /// Eye size assumed for the layout before the first frame.
  static constexpr int kDefaultEyeWidth = 1280;
  static constexpr int kDefaultEyeHeight = 720;

  explicit StereoView(ViewBackend backend, QWidget* parent = nullptr);
  ~StereoView() override;

  [[nodiscard]] ViewBackend backend() const { return backend_; }
  /// full: each eye fitted into its half at its aspect (also the preview's
  /// fit); half: each eye squeezed 2:1 for a half-SBS display.
  void setSbsMode(lapsurgie::video::SbsMode mode);
  [[nodiscard]] lapsurgie::video::SbsMode sbsMode() const { return mode_; }
  void setOverlay(StereoOverlay overlay);
  /// Draws only every `divisor`-th frame shown (1: each one). The preview
  /// uses 2 while the HMD window shows every frame to the surgeon: the GUI
  /// thread's time goes to the HMD. Overlay changes still draw the newest frame.
  void setFrameDivisor(int divisor);
  [[nodiscard]] int frameDivisor() const { return frame_divisor_; }
  /// Where the eyes go now, for the widget's current size and frame.
  [[nodiscard]] lapsurgie::video::SbsLayout currentLayout() const;
  [[nodiscard]] const std::optional<devices::video::StereoFrame>& frame() const { return frame_; }
  /// Why the frame is not shown (a format this backend does not draw), "" when it is.
  [[nodiscard]] QString problem() const { return problem_; }

  // For the surfaces (the backend widgets).
  [[nodiscard]] const StereoOverlay& overlay() const { return overlay_; }
  /// A surface put the current frame on screen (GL: after the swap; raster: after paint).
  void notePresented(const devices::video::StereoFrame& frame);

 public slots:
  /// Shows this frame (kept alive by its storage until the next one).
  void showFrame(const lapsurgie::devices::video::StereoFrame& frame);
  void clearFrame();
  /// Repaints the overlay (its content changed) and draws again.
  void refresh();

 signals:
  /// A frame reached the screen; connect to VideoFeed::presented. Each
  /// frame once per view.
  void presented(const lapsurgie::devices::video::StereoFrame& frame);
  /// problem() changed.
  void problemChanged(const QString& problem);

 private:
  void set_problem(const QString& problem);

  ViewBackend backend_;
  lapsurgie::video::SbsMode mode_ = lapsurgie::video::SbsMode::full;
  StereoOverlay overlay_;
  std::optional<devices::video::StereoFrame> frame_;
  QString problem_;
  const void* presented_storage_ = nullptr;
  std::uint64_t presented_sequence_ = 0;
  bool presented_any_ = false;
  int frame_divisor_ = 1;
  int frames_skipped_ = 0;  ///< shown since the last one drawn
  detail::StereoSurface* surface_ = nullptr;  ///< a child widget of this view
};

}  // namespace lapsurgie::ui::video
