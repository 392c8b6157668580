#include "video/h264_recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace lapsurgie::devices::video::detail {

namespace {

// Leaky: a disk that cannot keep up loses recorded frames (up to the next key
// frame the file's picture is damaged), never the surgeon's view. 3 s of
// stream fits a slow flush. AVC with codec_data is what matroskamux takes.
constexpr const char* kBranch =
    "queue name=rec_queue leaky=downstream max-size-buffers=0 max-size-bytes=0 max-size-time=3000000000 ! "
    "h264parse ! video/x-h264,stream-format=avc,alignment=au ! "
    "matroskamux timecodescale=1 writing-app=lapsurgie-console ! "
    "filesink name=rec_file sync=false async=false";

}  // namespace

struct H264RecordingBranch::Shared {
  GstPad* tee_pad = nullptr;  ///< the tee's request pad (ref)
  GstPad* bin_pad = nullptr;  ///< the bin's ghost sink pad (ref)
  gulong gate_probe = 0;
  std::atomic<bool> key_frame_seen{false};
  std::atomic<std::uint64_t> frames_written{0};
  std::mutex mutex;
  std::condition_variable changed;
  bool send_eos = false;   ///< under mutex
  bool abandoned = false;  ///< under mutex: detach gave up waiting and unlinked itself
  bool unlinked = false;   ///< under mutex
  bool file_ended = false; ///< under mutex: EOS reached the filesink

  ~Shared() {
    if (tee_pad != nullptr) gst_object_unref(tee_pad);
    if (bin_pad != nullptr) gst_object_unref(bin_pad);
  }

  // Buffers on the tee pad: nothing before the first key frame.
  static GstPadProbeReturn gate(GstPad* /*pad*/, GstPadProbeInfo* info, gpointer data) {
    Shared& self = **static_cast<std::shared_ptr<Shared>*>(data);
    GstBuffer* buffer = GST_PAD_PROBE_INFO_BUFFER(info);
    if (!self.key_frame_seen.load()) {
      if (buffer == nullptr || GST_BUFFER_FLAG_IS_SET(buffer, GST_BUFFER_FLAG_DELTA_UNIT)) {
        return GST_PAD_PROBE_DROP;
      }
      self.key_frame_seen = true;
    }
    self.frames_written.fetch_add(1);
    return GST_PAD_PROBE_OK;
  }

  // Runs when no buffer is being pushed on the tee pad: unlink there.
  static GstPadProbeReturn unlink_when_idle(GstPad* pad, GstPadProbeInfo* /*info*/, gpointer data) {
    Shared& self = **static_cast<std::shared_ptr<Shared>*>(data);
    const std::lock_guard lock(self.mutex);
    if (self.abandoned) return GST_PAD_PROBE_REMOVE;
    if (self.gate_probe != 0) gst_pad_remove_probe(pad, self.gate_probe);
    self.gate_probe = 0;
    gst_pad_unlink(self.tee_pad, self.bin_pad);
    // Refused (the branch never played): nothing to wait for.
    if (self.send_eos && !gst_pad_send_event(self.bin_pad, gst_event_new_eos())) self.file_ended = true;
    self.unlinked = true;
    self.changed.notify_all();
    return GST_PAD_PROBE_REMOVE;
  }

  static GstPadProbeReturn on_file_event(GstPad* /*pad*/, GstPadProbeInfo* info, gpointer data) {
    Shared& self = **static_cast<std::shared_ptr<Shared>*>(data);
    if (GST_EVENT_TYPE(GST_PAD_PROBE_INFO_EVENT(info)) == GST_EVENT_EOS) {
      const std::lock_guard lock(self.mutex);
      self.file_ended = true;
      self.changed.notify_all();
    }
    return GST_PAD_PROBE_OK;
  }

  // Each probe holds the state alive until GStreamer drops the probe.
  static gulong add_probe(GstPad* pad, GstPadProbeType type, GstPadProbeCallback callback,
                          const std::shared_ptr<Shared>& shared) {
    return gst_pad_add_probe(pad, type, callback, new std::shared_ptr<Shared>(shared),
                             [](gpointer data) { delete static_cast<std::shared_ptr<Shared>*>(data); });
  }
};

std::string numbered_file(const std::string& file, int index) {
  if (index == 0) return file;
  const std::filesystem::path path(file);
  const std::filesystem::path numbered =
      path.parent_path() / (path.stem().string() + "_" + std::to_string(index) + path.extension().string());
  return numbered.string();
}

std::unique_ptr<H264RecordingBranch> H264RecordingBranch::attach(GstElement* pipeline, GstElement* tee,
                                                                 const std::string& file, std::string& error) {
  // filesink would report this on the bus, which the supervisor reads: say it here.
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "video recording: cannot create \"" + file + "\": " + std::strerror(errno);
    return {};
  }
  ::close(fd);
  GError* parse_error = nullptr;
  GstElement* bin = gst_parse_bin_from_description_full(kBranch, TRUE, nullptr, GST_PARSE_FLAG_FATAL_ERRORS,
                                                        &parse_error);
  if (parse_error != nullptr || bin == nullptr) {
    error = std::string("video recording: the branch \"") + kBranch +
            "\" could not be built: " + (parse_error != nullptr ? parse_error->message : "unknown error");
    if (parse_error != nullptr) g_error_free(parse_error);
    if (bin != nullptr) gst_object_unref(bin);
    return {};
  }
  std::unique_ptr<H264RecordingBranch> branch(new H264RecordingBranch());
  branch->file_ = file;
  branch->pipeline_ = GST_ELEMENT(gst_object_ref(pipeline));
  branch->tee_ = GST_ELEMENT(gst_object_ref(tee));
  branch->bin_ = GST_ELEMENT(gst_object_ref_sink(bin));
  gst_element_set_name(bin, "recording");
  GstElement* sink = gst_bin_get_by_name(GST_BIN(bin), "rec_file");
  g_object_set(sink, "location", file.c_str(), nullptr);
  auto shared = std::make_shared<Shared>();
  branch->shared_ = shared;
  GstPad* file_pad = gst_element_get_static_pad(sink, "sink");
  Shared::add_probe(file_pad, GST_PAD_PROBE_TYPE_EVENT_DOWNSTREAM, &Shared::on_file_event, shared);
  gst_object_unref(file_pad);
  gst_object_unref(sink);

  // The classic order: the branch plays before it is linked.
  gst_bin_add(GST_BIN(pipeline), bin);
  if (!gst_element_sync_state_with_parent(bin)) {
    error = "video recording: the branch writing \"" + file + "\" could not be started";
    gst_element_set_state(bin, GST_STATE_NULL);
    gst_bin_remove(GST_BIN(pipeline), bin);
    branch->detached_ = true;
    return {};
  }
  shared->bin_pad = gst_element_get_static_pad(bin, "sink");
  shared->tee_pad = gst_element_request_pad_simple(tee, "src_%u");
  if (shared->bin_pad == nullptr || shared->tee_pad == nullptr) {
    error = "video recording: the tee gave no pad for the branch";
    branch->detached_ = true;
    branch->remove_from_pipeline();
    return {};
  }
  shared->gate_probe = Shared::add_probe(shared->tee_pad, GST_PAD_PROBE_TYPE_BUFFER, &Shared::gate, shared);
  if (GST_PAD_LINK_FAILED(gst_pad_link(shared->tee_pad, shared->bin_pad))) {
    error = "video recording: the branch could not be linked to the tee";
    branch->detached_ = true;
    branch->remove_from_pipeline();
    return {};
  }
  return branch;
}

H264RecordingBranch::~H264RecordingBranch() {
  if (!detached_) detach(false, std::chrono::milliseconds(200));
  if (bin_ != nullptr) gst_object_unref(bin_);
  if (tee_ != nullptr) gst_object_unref(tee_);
  if (pipeline_ != nullptr) gst_object_unref(pipeline_);
}

std::uint64_t H264RecordingBranch::frames_written() const { return shared_ ? shared_->frames_written.load() : 0; }

bool H264RecordingBranch::contains(GstObject* object) const {
  return object != nullptr && bin_ != nullptr &&
         (object == GST_OBJECT(bin_) || gst_object_has_as_ancestor(object, GST_OBJECT(bin_)));
}

bool H264RecordingBranch::detach(bool finish_file, std::chrono::milliseconds timeout) {
  if (detached_) return true;
  detached_ = true;
  Shared& shared = *shared_;
  {
    const std::lock_guard lock(shared.mutex);
    shared.send_eos = finish_file;
  }
  // Called at once when the pad is idle, else right after the push in progress.
  Shared::add_probe(shared.tee_pad, GST_PAD_PROBE_TYPE_IDLE, &Shared::unlink_when_idle, shared_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool ended = false;
  {
    std::unique_lock lock(shared.mutex);
    if (!shared.changed.wait_until(lock, deadline, [&] { return shared.unlinked; })) {
      // A push that does not return: unlink here (thread-safe) without the
      // end of stream; the idle probe, when it runs, does nothing.
      shared.abandoned = true;
      lock.unlock();
      gst_pad_unlink(shared.tee_pad, shared.bin_pad);
      lock.lock();
    } else if (finish_file) {
      ended = shared.changed.wait_until(lock, deadline, [&] { return shared.file_ended; });
    }
  }
  remove_from_pipeline();
  return ended || !finish_file;
}

void H264RecordingBranch::remove_from_pipeline() {
  gst_element_set_state(bin_, GST_STATE_NULL);
  gst_bin_remove(GST_BIN(pipeline_), bin_);
  if (shared_ && shared_->tee_pad != nullptr) gst_element_release_request_pad(tee_, shared_->tee_pad);
}

}  // namespace lapsurgie::devices::video::detail
