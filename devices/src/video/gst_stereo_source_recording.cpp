// GstStereoSource's recording (docs/recording.md "Video"): the H.264 tee of
// an RTP pipeline gets an H264RecordingBranch while recording. A pipeline
// rebuilt after a loss continues the recording into the next numbered file
// (video_0.mkv, video_0_1.mkv, …): each pipeline's running time starts
// again, and a file holds one pipeline's times only.
#include <chrono>
#include <filesystem>
#include <system_error>

#include "video/gst_stereo_source.hpp"
#include "video/pipeline_descriptions.hpp"

namespace lapsurgie::devices::video::detail {

namespace {

constexpr std::chrono::milliseconds kFileEndTimeout{2000};  ///< EOS to reach the file (then it has its index)

}  // namespace

Expected<void> GstStereoSource::start_recording(const std::string& file) {
  if (!recordable_) {
    return Error{"video recording: refused for the " + std::string(lapsurgie::video::to_string(config_.kind)) +
                 " source: it receives no H.264 stream to save without re-encoding (only RTP/H.264 sources "
                 "record, and a custom pipeline needs a tee named \"" + kH264Tee + "\" after h264parse): " +
                 description_};
  }
  if (file.empty()) return Error{"video recording: no file given"};
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  std::error_code error_code;
  if (!parent.empty() && !std::filesystem::is_directory(parent, error_code)) {
    return Error{"video recording: \"" + file + "\": the directory \"" + parent.string() + "\" does not exist"};
  }
  const std::lock_guard lock(recording_mutex_);
  if (!recording_base_.empty()) {
    return Error{"video recording: already recording into \"" + recording_file() + "\"; stop that first"};
  }
  if (live_pipeline_ && live_tee_) {
    std::string error;
    branch_ = H264RecordingBranch::attach(live_pipeline_.get(), live_tee_.get(), file, error);
    if (!branch_) return Error{error};
  }  // else: the next pipeline the supervisor builds joins (join_recording)
  recording_base_ = file;
  recording_index_ = 0;
  index_used_ = false;
  set_recording_file(file);
  return {};
}

void GstStereoSource::stop_recording() {
  const std::lock_guard lock(recording_mutex_);
  if (recording_base_.empty()) return;
  if (branch_) branch_->detach(true, kFileEndTimeout);
  branch_.reset();
  recording_base_.clear();
  set_recording_file({});
}

std::string GstStereoSource::recording_file() const {
  const std::lock_guard lock(file_mutex_);
  return recording_file_;
}

void GstStereoSource::set_recording_file(std::string file) {
  const std::lock_guard lock(file_mutex_);
  recording_file_ = std::move(file);
}

std::string GstStereoSource::join_recording(GstElement* pipeline) {
  const std::lock_guard lock(recording_mutex_);
  live_pipeline_.reset(GST_ELEMENT(gst_object_ref(pipeline)));
  live_tee_.reset(gst_bin_get_by_name(GST_BIN(pipeline), kH264Tee));
  if (recording_base_.empty() || !live_tee_) return {};
  if (index_used_) {
    ++recording_index_;
    index_used_ = false;
  }
  const std::string file = numbered_file(recording_base_, recording_index_);
  std::string error;
  branch_ = H264RecordingBranch::attach(pipeline, live_tee_.get(), file, error);
  if (!branch_) {
    recording_base_.clear();
    set_recording_file({});
    return "; recording stopped: " + error;
  }
  set_recording_file(file);
  return recording_index_ == 0 ? "; recording into " + file : "; recording continues into " + file;
}

void GstStereoSource::leave_recording() {
  const std::lock_guard lock(recording_mutex_);
  if (branch_) {
    branch_->detach(true, kFileEndTimeout);
    if (branch_->frames_written() > 0) index_used_ = true;  // else the next pipeline reuses the name
    branch_.reset();
  }
  live_pipeline_.reset();
  live_tee_.reset();
}

bool GstStereoSource::absorb_recording_error(GstMessage* message) {
  if (GST_MESSAGE_TYPE(message) != GST_MESSAGE_ERROR) return false;
  GstObject* source = GST_MESSAGE_SRC(message);
  const std::lock_guard lock(recording_mutex_);
  if (branch_ && branch_->contains(source)) {
    // The file cannot be written (disk full, removed): the display goes on.
    branch_->detach(false, std::chrono::milliseconds(200));
    branch_.reset();
    recording_base_.clear();
    set_recording_file({});
    return true;
  }
  // A late message of a branch already removed.
  return live_pipeline_ && source != nullptr && source != GST_OBJECT(live_pipeline_.get()) &&
         !gst_object_has_as_ancestor(source, GST_OBJECT(live_pipeline_.get()));
}

}  // namespace lapsurgie::devices::video::detail
