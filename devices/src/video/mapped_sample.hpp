#pragma once
// A GstSample whose video frame is mapped for reading, kept alive for as long
// as a StereoFrame's views point into it (StereoFrame::storage).

#include <gst/gst.h>
#include <gst/video/video.h>

#include <memory>
#include <optional>
#include <string>

#include "lapsurgie/devices/video/stereo_frame.hpp"

namespace lapsurgie::devices::video::detail {

/// Eye size and pixel format of a stream, to notice a format change.
struct StreamFormat {
  int width = 0;  ///< of the whole image the sink receives
  int height = 0;
  GstVideoFormat format = GST_VIDEO_FORMAT_UNKNOWN;
  friend bool operator==(const StreamFormat&, const StreamFormat&) = default;
};
std::string to_string(const StreamFormat& format);

class MappedSample {
 public:
  /// Maps the sample's buffer (takes the sample's reference); null with
  /// `error` set when the caps are not raw video in I420 or BGRx.
  static std::unique_ptr<MappedSample> map(GstSample* sample, std::string& error);
  ~MappedSample();
  MappedSample(const MappedSample&) = delete;
  MappedSample& operator=(const MappedSample&) = delete;

  [[nodiscard]] StreamFormat format() const;
  [[nodiscard]] PixelFormat pixel_format() const;
  [[nodiscard]] GstClockTime pts() const;
  /// The columns [x0, x0 + width) of the image (x0, width even).
  [[nodiscard]] lapsurgie::video::ConstI420View i420(int x0, int width) const;
  [[nodiscard]] PackedView packed(int x0, int width) const;

 private:
  MappedSample() = default;
  GstSample* sample_ = nullptr;
  GstVideoFrame frame_{};
};

/// The stamp of the left eye of an I420 image, or nullopt.
std::optional<lapsurgie::video::FrameStamp> read_left_stamp(const lapsurgie::video::ConstI420View& left);

/// Maps an I420 buffer of `caps` for reading (or writing) and calls `use` with its view.
template <typename Use>
bool with_i420_buffer(GstCaps* caps, GstBuffer* buffer, GstMapFlags flags, Use&& use) {
  GstVideoInfo info;
  if (caps == nullptr || !gst_video_info_from_caps(&info, caps) ||
      GST_VIDEO_INFO_FORMAT(&info) != GST_VIDEO_FORMAT_I420) {
    return false;
  }
  GstVideoFrame frame;
  if (!gst_video_frame_map(&frame, &info, buffer, flags)) return false;
  lapsurgie::video::I420View view;
  view.width = GST_VIDEO_FRAME_WIDTH(&frame);
  view.height = GST_VIDEO_FRAME_HEIGHT(&frame);
  view.y = static_cast<std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0));
  view.y_stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0);
  view.u = static_cast<std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 1));
  view.u_stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 1);
  view.v = static_cast<std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 2));
  view.v_stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 2);
  use(view);
  gst_video_frame_unmap(&frame);
  return true;
}

}  // namespace lapsurgie::devices::video::detail
