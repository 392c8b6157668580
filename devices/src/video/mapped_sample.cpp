#include "video/mapped_sample.hpp"

namespace lapsurgie::devices::video::detail {

std::string to_string(const StreamFormat& format) {
  return std::to_string(format.width) + "×" + std::to_string(format.height) + " " +
         gst_video_format_to_string(format.format);
}

std::unique_ptr<MappedSample> MappedSample::map(GstSample* sample, std::string& error) {
  std::unique_ptr<MappedSample> mapped(new MappedSample());
  mapped->sample_ = sample;
  GstVideoInfo info;
  GstCaps* caps = gst_sample_get_caps(sample);
  if (caps == nullptr || !gst_video_info_from_caps(&info, caps)) {
    error = "the sink received a sample without raw video caps";
    return {};
  }
  const GstVideoFormat format = GST_VIDEO_INFO_FORMAT(&info);
  if (format != GST_VIDEO_FORMAT_I420 && format != GST_VIDEO_FORMAT_BGRx) {
    error = std::string("the sink received ") + gst_video_format_to_string(format) + ", expected I420 or BGRx";
    return {};
  }
  if (!gst_video_frame_map(&mapped->frame_, &info, gst_sample_get_buffer(sample), GST_MAP_READ)) {
    mapped->frame_.buffer = nullptr;
    error = "the sink's buffer could not be mapped";
    return {};
  }
  return mapped;
}

MappedSample::~MappedSample() {
  if (frame_.buffer != nullptr) gst_video_frame_unmap(&frame_);
  if (sample_ != nullptr) gst_sample_unref(sample_);
}

StreamFormat MappedSample::format() const {
  return {GST_VIDEO_FRAME_WIDTH(&frame_), GST_VIDEO_FRAME_HEIGHT(&frame_), GST_VIDEO_FRAME_FORMAT(&frame_)};
}

PixelFormat MappedSample::pixel_format() const {
  return GST_VIDEO_FRAME_FORMAT(&frame_) == GST_VIDEO_FORMAT_BGRx ? PixelFormat::bgrx : PixelFormat::i420;
}

GstClockTime MappedSample::pts() const { return GST_BUFFER_PTS(frame_.buffer); }

lapsurgie::video::ConstI420View MappedSample::i420(int x0, int width) const {
  lapsurgie::video::ConstI420View view;
  view.width = GST_VIDEO_FRAME_WIDTH(&frame_);
  view.height = GST_VIDEO_FRAME_HEIGHT(&frame_);
  view.y = static_cast<const std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame_, 0));
  view.y_stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame_, 0);
  view.u = static_cast<const std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame_, 1));
  view.u_stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame_, 1);
  view.v = static_cast<const std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame_, 2));
  view.v_stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame_, 2);
  return view.columns(x0, width);
}

PackedView MappedSample::packed(int x0, int width) const {
  PackedView view;
  view.width = width;
  view.height = GST_VIDEO_FRAME_HEIGHT(&frame_);
  view.stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame_, 0);
  view.data = static_cast<const std::uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame_, 0)) + 4 * x0;
  return view;
}

std::optional<lapsurgie::video::FrameStamp> read_left_stamp(const lapsurgie::video::ConstI420View& left) {
  return lapsurgie::video::read_timestamp_strip(left);
}

}  // namespace lapsurgie::devices::video::detail
