#include "sim_setup.hpp"

#include <chrono>
#include <csignal>
#include <iostream>
#include <sstream>
#include <thread>

#include "shutdown_signal.hpp"

namespace lapsurgie::app {

// One line per event: "lapsurgie-sim: [   1.234 s] command_timeout: left arm holding, …".
void print_sim_event(double t, const std::string& name, const std::string& message) {
  std::ostringstream line;
  line << kSimName << ": [";
  line.setf(std::ios::fixed);
  line.precision(3);
  line.width(8);
  line << t << " s] " << name << ": " << message << '\n';
  std::cerr << line.str();
}

// "1234 frames rendered (59.9 fps), 1230 pushed, 4 dropped by the sender, …,
// render p50 3.1 ms p99 5.2 ms".
std::string describe(const VideoStreamStatistics& s) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(1);
  line << s.frames_rendered << " frames rendered (" << s.sustained_fps() << " fps), "
       << s.frames_pushed << " pushed, " << s.frames_dropped_by_sender
       << " dropped by the sender, " << s.ticks_skipped << " frame times skipped, render p50 "
       << s.render.quantile(0.5) * 1e3 << " ms p99 " << s.render.quantile(0.99) * 1e3 << " ms";
  if (!s.error.empty()) line << ", error: " << s.error;
  return line.str();
}


std::optional<SimInputs> load_sim_inputs(const SimOptions& options) {
  SimInputs loaded;
  if (options.trainer_file) {
    auto box = sim::load_trainer_box(*options.trainer_file);
    if (!box) {
      std::cerr << kSimName << ": " << box.error().message << "\n";
      return std::nullopt;
    }
    loaded.box = std::move(box).value();
  } else {
    loaded.box = sim::shipped_trainer_box();
  }
  if (options.profile_file) {
    auto profile = kinematics::load_profile(*options.profile_file);
    if (!profile) {
      std::cerr << kSimName << ": " << profile.error().message << "\n";
      return std::nullopt;
    }
    loaded.profile = std::move(profile).value();
    loaded.profile_source = *options.profile_file;
  } else {
    loaded.profile = kinematics::shipped_profile();
    loaded.profile_source = "shipped (" + loaded.profile.name + ")";
  }
  loaded.camera = sim::kDefaultStereoCamera;
  loaded.camera_source = "default";
  if (options.video.camera_file) {
    auto camera = sim::load_stereo_camera(*options.video.camera_file);
    if (!camera) {
      std::cerr << kSimName << ": " << camera.error().message << "\n";
      return std::nullopt;
    }
    loaded.camera = camera.value();
    loaded.camera_source = *options.video.camera_file;
  }
  if (options.video.fps) loaded.camera.fps = *options.video.fps;
  return loaded;
}

// The calibration camera's stream, when asked for; an error when it cannot exist.
Expected<std::unique_ptr<VideoStream>> calib_camera_stream(const SimOptions& options, const sim::TrainerBox& box,
                                                            const sim::SceneMailbox& scenes) {
  if (!options.calib_camera.enabled()) return std::unique_ptr<VideoStream>();
  VideoStreamSettings stream;
  stream.name = "calibration camera";
  stream.host = options.video.host;
  stream.port = options.calib_camera.port;
  stream.camera = box.calibration_camera.camera;
  if (options.calib_camera.fps) stream.camera.fps = *options.calib_camera.fps;
  stream.camera_source = "trainer box " + box.source + ", calibration_camera";
  stream.content = {sim::Viewpoint::calibration_camera, false};
  return VideoStream::create(stream, scenes);
}

Expected<std::unique_ptr<VideoStream>> endoscope_stream(const SimOptions& options, const SimInputs& inputs,
                                                         const sim::SceneMailbox& scenes) {
  if (!options.video.enabled()) return std::unique_ptr<VideoStream>();
  VideoStreamSettings stream;
  stream.host = options.video.host;
  stream.port = options.video.port;
  stream.camera = inputs.camera;
  stream.camera_source = inputs.camera_source;
  stream.content.tip_target = options.calibration_targets;
  stream.srtp_key_file = options.video.srtp_key_file.value_or("");
  return VideoStream::create(stream, scenes);
}

std::string wait_for_stop(const SimOptions& options, const teleop::LoopClock& clock, double t0,
                          const std::function<void()>& each) {
  while (true) {
    if (shutdown_requested()) return shutdown_signal() == SIGTERM ? "SIGTERM" : "SIGINT";
    if (options.run_for && clock.now() - t0 >= *options.run_for) return "run-for";
    each();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace lapsurgie::app
