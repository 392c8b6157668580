#pragma once
// What both of lapsurgie-sim's modes (--robot arms|g1) set up alike: the
// inputs (trainer box, instrument profile, stereo camera), the rendered
// streams (endoscope, calibration camera) and the event lines on stderr.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/loop_clock.hpp"
#include "sim_options.hpp"
#include "video_stream.hpp"

namespace lapsurgie::app {

inline constexpr const char* kSimName = "lapsurgie-sim";

/// One line per event: "lapsurgie-sim: [   1.234 s] command_timeout: left arm holding, …".
void print_sim_event(double t, const std::string& name, const std::string& message);

/// "1234 frames rendered (59.9 fps), 1230 pushed, 4 dropped by the sender, …, render p50 3.1 ms p99 5.2 ms".
std::string describe(const VideoStreamStatistics& s);

struct SimInputs {
  sim::TrainerBox box;
  kinematics::InstrumentProfile profile;
  std::string profile_source;
  sim::StereoCamera camera;
  std::string camera_source;
};

/// The files the options name, or the shipped ones; prints why not and returns none.
std::optional<SimInputs> load_sim_inputs(const SimOptions& options);

/// The endoscope's stream (--video-port), when asked for; an error when it cannot exist.
Expected<std::unique_ptr<VideoStream>> endoscope_stream(const SimOptions& options, const SimInputs& inputs,
                                                         const sim::SceneMailbox& scenes);
/// The calibration camera's stream (--calib-camera-port), likewise.
Expected<std::unique_ptr<VideoStream>> calib_camera_stream(const SimOptions& options, const sim::TrainerBox& box,
                                                            const sim::SceneMailbox& scenes);

/// Calls `each` every 20 ms until SIGINT/SIGTERM (the handlers must be
/// installed) or --run-for after `t0` on `clock`; returns why it stopped
/// ("SIGINT", "SIGTERM", "run-for").
std::string wait_for_stop(const SimOptions& options, const teleop::LoopClock& clock, double t0,
                          const std::function<void()>& each);

}  // namespace lapsurgie::app
