#pragma once
// The backend widgets of a StereoView; each fills its view and reads the
// view's frame, layout and overlay when it paints.

#include <QRect>
#include <QWidget>

#include "lapsurgie/ui/video/stereo_view.hpp"

namespace lapsurgie::ui::video::detail {

QWidget* make_raster_surface(StereoView& view);
QWidget* make_gl_surface(StereoView& view);

inline QRect to_qrect(const lapsurgie::video::PixelRect& rect) { return {rect.x, rect.y, rect.width, rect.height}; }

/// Identity of a frame (the same pixels delivered once), to report each once.
inline bool same_frame(const devices::video::StereoFrame& frame, const void* storage, std::uint64_t sequence) {
  return frame.storage.get() == storage && frame.sequence == sequence;
}

}  // namespace lapsurgie::ui::video::detail
