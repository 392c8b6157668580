#include "demo_calibration.hpp"

#include <chrono>
#include <cstdio>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "calibration_setup.hpp"
#include "video_setup.hpp"

namespace lapsurgie::app {
namespace {

constexpr std::int64_t kFrameIntervalNs = 100'000'000;  // detection at ≤ 10 frames/s

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Expected<DemoCalibrationCamera> plan_demo_calibration_camera() {
  auto port = free_udp_port();
  if (!port) return port.error();
  DemoCalibrationCamera camera;
  camera.port = port.value();
  camera.simulator_arguments = {"--calibration-targets", "--calib-camera-port", std::to_string(camera.port)};
  return camera;
}

video::VideoSourceConfig calibration_camera_source(const calibration::CalibrationConfig& config, int port) {
  video::VideoSourceConfig source;
  source.kind = video::SourceKind::rtp_h264;
  source.eye_width = config.calibration_camera_intrinsics.width;
  source.eye_height = config.calibration_camera_intrinsics.height;
  source.fps = 10.0;
  source.address = "127.0.0.1";
  source.port = port;
  source.stall_timeout = 1.0;
  return source;
}

DemoRcmCalibration::DemoRcmCalibration(const calibration::CalibrationConfig& config, std::filesystem::path directory)
    : session_(config.trainer_board, config.calibration_camera_intrinsics, config.base_T_calibration_camera),
      directory_(std::move(directory)) {}

Expected<std::unique_ptr<DemoRcmCalibration>> DemoRcmCalibration::start(const calibration::CalibrationConfig& config,
                                                                        int port, std::filesystem::path directory) {
  std::unique_ptr<DemoRcmCalibration> calibration(new DemoRcmCalibration(config, std::move(directory)));
  auto source = devices::video::make_stereo_source(calibration_camera_source(config, port));
  if (!source) return Error{"calibration camera: " + source.error().message};
  calibration->source_ = std::move(source).value();
  calibration->started_ns_ = steady_ns();
  DemoRcmCalibration* self = calibration.get();
  devices::video::SourceCallbacks callbacks;
  callbacks.on_frame = [self](const devices::video::StereoFrame& frame) { self->on_frame(frame); };
  if (auto started = calibration->source_->start(std::move(callbacks)); !started) {
    return Error{"calibration camera: " + started.error().message};
  }
  return calibration;
}

DemoRcmCalibration::~DemoRcmCalibration() {
  if (source_) source_->stop();
}

void DemoRcmCalibration::on_frame(const devices::video::StereoFrame& frame) {
  if (finished_) return;
  const std::int64_t now = steady_ns();
  if (now - started_ns_ > static_cast<std::int64_t>(kTimeoutS * 1e9)) {
    finish(Error{"no RCM calibration after " + std::to_string(static_cast<int>(kTimeoutS)) + " s of the calibration camera (" +
                 std::to_string(frames_seen_) + " frames; last refusal: " + session_.progress().last_reason + ")"});
    return;
  }
  if (now - last_frame_ns_ < kFrameIntervalNs || frame.format != devices::video::PixelFormat::i420) return;
  last_frame_ns_ = now;
  ++frames_seen_;
  const auto& left = frame.left_i420;
  const calibration::GrayImageView grey{left.y, left.width, left.height, left.y_stride};
  if (!session_.add_frame(grey, "calibration camera frame " + std::to_string(frames_seen_)).kept()) return;
  const calibration::SessionProgress progress = session_.progress();
  if (progress.frames_kept < progress.frames_needed) return;
  auto solved = session_.solve(calibration::unix_millis_now());
  if (!solved) {
    if (progress.frames_kept >= 3 * progress.frames_needed) finish(Error{"RCM solve refused: " + solved.error().message});
    return;
  }
  const calibration::RcmResult& result = solved.value();
  auto written = calibration::write_calibration_file(calibration::rcm_file(directory_), calibration::rcm_to_json(result));
  if (!written) {
    finish(Error{written.error().message});
    return;
  }
  char spread[64];
  std::snprintf(spread, sizeof spread, "%.2f / %.2f mm", result.port_spread[0] * 1e3, result.port_spread[1] * 1e3);
  finish("RCM calibrated from " + std::to_string(result.frames_used) + " calibration-camera frames: left " +
         millimetres(result.base_p_rcm[0]) + ", right " + millimetres(result.base_p_rcm[1]) + ", spread " + spread +
         ", written to " + written.value().string());
}

void DemoRcmCalibration::finish(Expected<std::string> result) {
  const std::lock_guard lock(result_mutex_);
  result_ = std::move(result);
  finished_ = true;
}

std::optional<Expected<std::string>> DemoRcmCalibration::poll() {
  if (!finished_ || reported_) return std::nullopt;
  source_->stop();  // not from its own thread: here
  reported_ = true;
  const std::lock_guard lock(result_mutex_);
  return result_;
}

}  // namespace lapsurgie::app
