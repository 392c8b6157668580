#pragma once
// The backend surfaces of a StereoView; each is a child widget of its view
// and reads the view's frame, layout and overlay when it draws.

#include <QRect>
#include <QWidget>

#include "lapsurgie/ui/video/stereo_view.hpp"

namespace lapsurgie::ui::video::detail {

class StereoSurface {
 public:
  virtual ~StereoSurface() = default;
  [[nodiscard]] virtual QWidget* widget() = 0;
  /// The view's frame (or its problem) changed: draw again soon.
  virtual void frameChanged() = 0;
  /// What the overlay paints changed: paint it again, then draw.
  virtual void overlayChanged() = 0;
};

StereoSurface* make_raster_surface(StereoView& view);
StereoSurface* make_gl_surface(StereoView& view);

inline QRect to_qrect(const lapsurgie::video::PixelRect& rect) { return {rect.x, rect.y, rect.width, rect.height}; }

inline bool same_layout(const lapsurgie::video::SbsLayout& a, const lapsurgie::video::SbsLayout& b) {
  return a.left == b.left && a.right == b.right && a.output_width == b.output_width &&
         a.output_height == b.output_height;
}

/// Identity of a frame (the same pixels delivered once), to report each once.
inline bool same_frame(const devices::video::StereoFrame& frame, const void* storage, std::uint64_t sequence) {
  return frame.storage.get() == storage && frame.sequence == sequence;
}

}  // namespace lapsurgie::ui::video::detail
