#include "lapsurgie/ui/video/stereo_view.hpp"

#include <QVBoxLayout>
#include <algorithm>

#include "stereo_surfaces.hpp"

namespace lapsurgie::ui::video {

namespace dv = devices::video;

dv::PixelFormat source_format_for(ViewBackend backend) {
  return backend == ViewBackend::opengl ? dv::PixelFormat::i420 : dv::PixelFormat::bgrx;
}

ViewBackend preferred_view_backend() { return opengl_available() ? ViewBackend::opengl : ViewBackend::raster; }

StereoView::StereoView(ViewBackend backend, QWidget* parent) : QWidget(parent), backend_(backend) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  surface_ = backend == ViewBackend::opengl ? detail::make_gl_surface(*this) : detail::make_raster_surface(*this);
  layout->addWidget(surface_->widget());
  setMinimumSize(160, 90);
}

StereoView::~StereoView() = default;

void StereoView::setSbsMode(lapsurgie::video::SbsMode mode) {
  mode_ = mode;
  refresh();
}

void StereoView::setOverlay(StereoOverlay overlay) {
  overlay_ = std::move(overlay);
  refresh();
}

void StereoView::setFrameDivisor(int divisor) {
  frame_divisor_ = std::max(divisor, 1);
  frames_skipped_ = 0;
}

lapsurgie::video::SbsLayout StereoView::currentLayout() const {
  const int eye_width = frame_ ? frame_->eye_width() : kDefaultEyeWidth;
  const int eye_height = frame_ ? frame_->eye_height() : kDefaultEyeHeight;
  // sbs_layout wants an even output width: the odd last column stays black.
  return lapsurgie::video::sbs_layout(mode_, eye_width, eye_height, surface_->widget()->width() & ~1,
                                      surface_->widget()->height());
}

void StereoView::showFrame(const dv::StereoFrame& frame) {
  frame_ = frame;
  if (backend_ == ViewBackend::raster && frame.format != dv::PixelFormat::bgrx) {
    set_problem(tr("This display has no OpenGL: the video source must deliver BGRx frames "
                   "(SourceOptions.output = bgrx), it delivers I420."));
  } else if (frame.eye_width() <= 0 || frame.eye_height() <= 0) {
    set_problem(tr("The video source delivered an empty frame (%1 × %2).").arg(frame.eye_width()).arg(frame.eye_height()));
  } else {
    set_problem({});
  }
  if (++frames_skipped_ < frame_divisor_ && problem_.isEmpty()) return;
  frames_skipped_ = 0;
  surface_->frameChanged();
}

void StereoView::clearFrame() {
  frame_.reset();
  set_problem({});
  surface_->frameChanged();
}

void StereoView::refresh() { surface_->overlayChanged(); }

void StereoView::notePresented(const dv::StereoFrame& frame) {
  if (!problem_.isEmpty()) return;
  if (presented_any_ && detail::same_frame(frame, presented_storage_, presented_sequence_)) return;
  presented_any_ = true;
  presented_storage_ = frame.storage.get();
  presented_sequence_ = frame.sequence;
  emit presented(frame);
}

void StereoView::set_problem(const QString& problem) {
  if (problem == problem_) return;
  problem_ = problem;
  emit problemChanged(problem_);
}

}  // namespace lapsurgie::ui::video
