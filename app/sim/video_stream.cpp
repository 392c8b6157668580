#include "video_stream.hpp"

#include <netdb.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <sys/socket.h>

#include <chrono>
#include <cmath>
#include <ctime>

#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::app {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t realtime_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

// udpsink sends to a name that does not resolve without an error: check first.
std::string resolve_problem(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int status = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (found != nullptr) freeaddrinfo(found);
  return status == 0 ? std::string() : std::string(gai_strerror(status));
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

Expected<std::unique_ptr<VideoStream>> VideoStream::create(const VideoStreamSettings& settings,
                                                           const sim::SceneMailbox& scenes) {
  if (auto why = sim::find_stereo_camera_violation(settings.camera); !why.empty()) {
    return Error{"camera " + settings.camera_source + ": " + why};
  }
  const int width = 2 * settings.camera.eye_width;
  if (video::timestamp_strip_height(width) == 0 ||
      video::timestamp_strip_height(width) > settings.camera.eye_height) {
    return Error{"camera " + settings.camera_source + ": a " + std::to_string(width) + "×" +
                 std::to_string(settings.camera.eye_height) +
                 " side-by-side image has no room for the timestamp strip (at least " +
                 std::to_string(video::kStampMinWidth) + " px wide)"};
  }
  if (auto problem = resolve_problem(settings.host); !problem.empty()) {
    return Error{"--video-host " + settings.host + ": " + problem};
  }
  devices::video::H264SenderOptions options;
  options.host = settings.host;
  options.port = settings.port;
  options.width = width;
  options.height = settings.camera.eye_height;
  options.fps = settings.camera.fps;
  options.srtp_key_file = settings.srtp_key_file;
  auto sender = devices::video::H264Sender::create(options);
  if (!sender) return sender.error();
  return std::unique_ptr<VideoStream>(
      new VideoStream(settings, scenes, std::move(sender).value()));
}

VideoStream::VideoStream(const VideoStreamSettings& settings, const sim::SceneMailbox& scenes,
                         std::unique_ptr<devices::video::H264Sender> sender)
    : settings_(settings),
      scenes_(scenes),
      sender_(std::move(sender)),
      renderer_(settings.camera, {}, settings.content),
      image_(renderer_.image_width(), renderer_.image_height()) {}

VideoStream::~VideoStream() { stop(); }

void VideoStream::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  // Ordinary scheduling on purpose: the measured loop runs real-time and
  // must never wait for a frame.
  thread_ = std::thread([this] { run(); });
}

void VideoStream::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (sender_) {
    const auto counters = sender_->counters();
    statistics_.frames_pushed = counters.frames_pushed;
    statistics_.frames_dropped_by_sender = counters.frames_dropped;
    if (statistics_.error.empty()) statistics_.error = sender_->error();
    sender_.reset();  // ends the pipeline
  }
}

std::optional<std::string> VideoStream::take_failure() {
  const std::lock_guard lock(failure_mutex_);
  std::optional<std::string> out;
  out.swap(failure_);
  return out;
}

void VideoStream::run() {
  // Rendering yields to the patient side's control path (the DDS threads at
  // nice 0, the arm loop at SCHED_FIFO), as the encoder's threads do.
  constexpr int kRenderNice = 10;
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), kRenderNice);
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / settings_.camera.fps));
  const Clock::time_point first = Clock::now();
  Clock::time_point next = first;
  while (!stop_.load()) {
    if (const std::optional<sim::SceneSnapshot> scene = scenes_.latest()) {
      if (!frame(*scene)) break;
    } else {
      ++statistics_.ticks_without_scene;
    }
    next += period;
    const Clock::time_point now = Clock::now();
    while (next <= now) {  // late: skip the missed frame times
      next += period;
      ++statistics_.ticks_skipped;
    }
    std::this_thread::sleep_until(next);
  }
  statistics_.duration = seconds_since(first);
}

bool VideoStream::frame(const sim::SceneSnapshot& scene) {
  const std::int64_t capture_ns = realtime_ns();
  const Clock::time_point render_start = Clock::now();
  const video::I420View view = image_.view();
  if (!renderer_.render(scene, view)) {
    statistics_.error = "the renderer refused the scene (no trainer box)";
  } else if (!video::write_timestamp_strip(view, video::FrameStamp{capture_ns, frame_index_})) {
    statistics_.error = "the timestamp strip does not fit the image";
  } else {
    ++frame_index_;
    ++statistics_.frames_rendered;
    statistics_.render.add(seconds_since(render_start));

    const Clock::time_point push_start = Clock::now();
    const bool accepted = sender_->push(view, capture_ns);
    statistics_.push.add(seconds_since(push_start));
    if (accepted) return true;
    statistics_.error = sender_->error();
    if (statistics_.error.empty()) return true;  // dropped: the encoder was busy (counted there)
    ++statistics_.push_failures;
  }
  const std::lock_guard lock(failure_mutex_);
  failure_ = statistics_.error;
  return false;
}

}  // namespace lapsurgie::app
