// lapsurgie-sim: the patient side without a robot (architecture.md). The
// composition root: options, trainer box and profile, the simulator, the DDS
// patient-side link, the measured loop thread, the rendered endoscope stream
// (--video-port), the calibration camera's stream (--calib-camera-port), the
// offline calibration views (--write-calibration-views), and an orderly stop
// on SIGINT/SIGTERM or --run-for.
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>


#include "calibration_views_writer.hpp"
#include "command_mailbox.hpp"
#include "lapsurgie/build_info.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/task_event_publisher.hpp"
#include "lapsurgie/devices/runtime_info.hpp"
#include "lapsurgie/devices/video/srtp_key.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/loop_clock.hpp"
#include "shutdown_signal.hpp"
#include "sim_loop.hpp"
#include "sim_options.hpp"
#include "g1_sim.hpp"
#include "sim_report.hpp"
#include "sim_setup.hpp"
#include "task_event_relay.hpp"
#include "video_stream.hpp"

namespace {

using lapsurgie::teleop::Arm;
namespace app = lapsurgie::app;
namespace dds = lapsurgie::devices::dds;
namespace sim = lapsurgie::sim;

constexpr const char* kName = app::kSimName;

// The DDS threads only post here; the loop takes the commands each cycle.
dds::PatientSideCallbacks mailbox_callbacks(app::CommandMailbox& mailbox,
                                            const lapsurgie::teleop::LoopClock& clock) {
  dds::PatientSideCallbacks callbacks;
  callbacks.on_servo_cp = [&mailbox, &clock](Arm arm, const dds::ServoCommand& received) {
    sim::ServoCpCommand command;
    command.t = clock.now();
    command.stamp = received.pose.stamp();
    command.received_wall = received.received;
    command.frame_id = received.pose.frame_id;
    command.base_p_ee = received.pose.position;
    command.q_xyzw = received.pose.quaternion_xyzw;
    mailbox.post_servo(arm, std::move(command));
  };
  callbacks.on_jaw = [&mailbox, &clock](Arm arm, double stamp, double jaw) {
    mailbox.post_jaw(arm, sim::JawCommand{clock.now(), stamp, jaw});
  };
  callbacks.on_rejected = [&mailbox](const std::string& topic, const std::string& problem) {
    mailbox.post_rejected(topic, problem);
  };
  return callbacks;
}

int run(const app::SimOptions& options) {
  const auto inputs = app::load_sim_inputs(options);
  if (!inputs) return 1;
  if (options.robot == app::SimRobot::g1 && !options.write_calibration_views) return app::run_g1(options, *inputs);
  if (options.write_calibration_views) {
    const auto written = app::write_calibration_views(*options.write_calibration_views, inputs->box,
                                                      inputs->profile, inputs->camera);
    if (!written) {
      std::cerr << kName << ": --write-calibration-views: " << written.error().message << "\n";
      return 1;
    }
    if (!options.quiet) {
      std::cerr << kName << ": wrote " << *options.write_calibration_views << ": " << *written
                << "\n";
    }
    return 0;
  }
  if (!app::install_shutdown_handlers()) {
    std::perror("lapsurgie-sim: sigaction");
    return 1;
  }

  lapsurgie::teleop::MonotonicClock clock;
  dds::DdsSettings settings;
  settings.domain_id = options.domain;
  settings.loopback_only = options.loopback_only;
  settings.security_keystore = options.security_keystore.value_or("");  // docs/security.md
  settings.security_enclave = options.enclave;
  settings.command_deadline = options.follower.command_timeout;
  settings.base_frame = options.base_frame.value_or(settings.base_frame);
  auto valid = dds::validate(settings);
  if (!valid) {
    std::cerr << kName << ": " << valid.error().message << "\n";
    return 1;
  }
  app::CommandMailbox mailbox;  // before the link: the link's callbacks post into it
  auto link = dds::PatientSideLink::create(valid.value(), mailbox_callbacks(mailbox, clock));
  if (!link) {
    std::cerr << kName << ": DDS: " << link.error().message << "\n";
    return 1;
  }
  // The task's events (docs/study.md), on the link's participant. Without
  // their writer (a keystore issued before the topic existed denies it) the
  // arms still work: said once, even when quiet, and the events are only printed.
  auto task_publisher = dds::TaskEventPublisher::create(valid.value());
  if (!task_publisher) {
    std::cerr << kName << ": DDS (task events): " << task_publisher.error().message
              << " (the task's events are not published; docs/security.md)\n";
  }

  // Time starts here, after the DDS set-up: --run-for and the report's
  // duration are the simulated time.
  const double t0 = clock.now();
  sim::SimulatorOptions simulator_options;
  simulator_options.arm.follower = options.follower;
  simulator_options.arm.base_frame = valid.value().base_frame;
  simulator_options.start_disabled = options.start_disabled;
  auto created = sim::PatientSimulator::create(inputs->box, inputs->profile, simulator_options, t0);
  if (!created) {
    std::cerr << kName << ": " << created.error().message << "\n";
    return 1;
  }
  sim::PatientSimulator simulator = std::move(created).value();
  app::SimLoop loop(simulator, *link.value(), mailbox, clock, options.rate);
  app::TaskEventRelay task_relay(task_publisher ? task_publisher.value().get() : nullptr, t0, options.quiet);
  auto created_video = app::endoscope_stream(options, *inputs, loop.scene());
  if (!created_video) {
    // A requested stream that cannot exist is an error, never a silent absence.
    std::cerr << kName << ": video: " << created_video.error().message << "\n";
    return 1;
  }
  std::unique_ptr<app::VideoStream> video = std::move(created_video).value();
  auto created_calib = app::calib_camera_stream(options, inputs->box, loop.scene());
  if (!created_calib) {
    std::cerr << kName << ": calibration camera: " << created_calib.error().message << "\n";
    return 1;
  }
  std::unique_ptr<app::VideoStream> calib = std::move(created_calib).value();
  if (!options.quiet) {
    std::ostringstream what;
    what << "domain " << options.domain << ", trainer box " << inputs->box.source << ", profile "
         << inputs->profile_source << ", " << options.rate << " Hz, tau "
         << options.follower.tau * 1e3 << " ms, command timeout "
         << options.follower.command_timeout * 1e3 << " ms, robot "
         << lapsurgie::teleop::to_string(simulator.operating_state());
    if (video) {
      const sim::StereoCamera& c = inputs->camera;
      what << ", video RTP/H.264 to " << options.video.host << ":" << options.video.port << ", "
           << 2 * c.eye_width << "x" << c.eye_height << " side by side at " << c.fps
           << " fps, camera " << inputs->camera_source;
      if (options.calibration_targets) what << ", tip target drawn";
    }
    if (calib) {
      const sim::StereoCamera& c = calib->settings().camera;
      what << ", calibration camera RTP/H.264 to " << options.video.host << ":"
           << options.calib_camera.port << ", " << 2 * c.eye_width << "x" << c.eye_height
           << " side by side at " << c.fps << " fps";
    }
    app::print_sim_event(0.0, "start", what.str());
  }
  loop.start();
  if (video) video->start();
  if (calib) calib->start();
  bool video_failed = false;

  const auto print_events = [&] {
    for (const auto& event : loop.take_events()) {
      if (!options.quiet) app::print_sim_event(event.t - t0, event.name, event.message);
    }
    task_relay.relay(loop.take_task_events());
    for (const auto& text : mailbox.take_rejected()) {
      if (!options.quiet) app::print_sim_event(clock.now() - t0, "message_rejected", text);
    }
    for (app::VideoStream* stream : {video.get(), calib.get()}) {
      if (stream == nullptr) continue;
      if (auto failure = stream->take_failure()) {
        video_failed = true;  // printed even when quiet: the stream the user asked for is gone
        app::print_sim_event(clock.now() - t0, "video_failed",
                    stream->settings().name + ": " + *failure + " (the stream has stopped)");
      }
    }
  };
  const std::string stop_reason = app::wait_for_stop(options, clock, t0, print_events);

  if (video) video->stop();
  if (calib) calib->stop();
  loop.stop();
  print_events();
  const double t_stop = clock.now();
  simulator.set_operating_state(lapsurgie::teleop::RobotOperatingState::disabled, t_stop);
  link.value()->publish_operating_state(
      app::operating_report(lapsurgie::teleop::RobotOperatingState::disabled));
  for (const auto& event : simulator.take_events()) {
    if (!options.quiet) app::print_sim_event(event.t - t0, event.name, event.message);
  }
  task_relay.relay(simulator.take_task_events());

  const auto link_statistics = link.value()->statistics();
  if (!options.quiet) {
    std::ostringstream what;
    what << "after " << t_stop - t0 << " s (" << stop_reason << "): " << loop.statistics().cycles
         << " cycles, " << loop.statistics().missed_deadlines << " missed deadlines, "
         << loop.measured_published() << " measured samples published, "
         << link_statistics.servo_received << " servo_cp received";
    app::print_sim_event(t_stop - t0, "stop", what.str());
  }
  if (video) {
    if (!video->statistics().error.empty()) video_failed = true;
    if (!options.quiet) app::print_sim_event(t_stop - t0, "video", app::describe(video->statistics()));
  }
  if (calib) {
    if (!calib->statistics().error.empty()) video_failed = true;
    if (!options.quiet) {
      app::print_sim_event(t_stop - t0, "calibration_camera_video", app::describe(calib->statistics()));
    }
  }
  if (options.report_file) {
    app::RunSummary summary;
    summary.options = &options;
    summary.trainer_source = inputs->box.source;
    summary.profile_source = inputs->profile_source;
    summary.duration = t_stop - t0;
    summary.stop_reason = stop_reason;
    summary.loop = &loop.statistics();
    summary.realtime = loop.realtime();
    summary.measured_published = loop.measured_published();
    summary.operating_state_published = loop.operating_state_published() + 1;
    summary.mailbox_dropped = mailbox.dropped();
    summary.link_servo_received = link_statistics.servo_received;
    summary.matched_command_writers = link_statistics.matched_command_writers;
    summary.matched_measured_readers = link_statistics.matched_measured_readers;
    summary.link_rejected = link_statistics.rejected;
    summary.base_frame = valid.value().base_frame;
    summary.second_writers_refused = link_statistics.second_writers_refused;
    summary.second_writer_samples_dropped = link_statistics.second_writer_samples_dropped;
    summary.video = video.get();
    summary.calib_camera = calib.get();
    summary.task = &task_relay.tally();
    if (task_publisher) summary.task_link = task_publisher.value()->statistics();
    const auto written =
        app::write_sim_report(app::make_sim_report(simulator, summary), *options.report_file);
    if (!written) {
      std::cerr << kName << ": " << written.error().message << "\n";
      return 1;
    }
  }
  return video_failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto command = app::parse_sim_arguments(argc, argv);
  if (!command) {
    std::cerr << kName << ": " << command.error().message << "\n" << app::sim_usage();
    return 2;
  }
  switch (command->action) {
    case app::SimCommand::Action::help:
      std::cout << app::sim_usage();
      return 0;
    case app::SimCommand::Action::version: {
      const auto devices = lapsurgie::devices::device_stack_info();
      std::cout << lapsurgie::describe(lapsurgie::core_build_info()) << ", Fast DDS "
                << devices.fastdds_version << "\n";
      return 0;
    }
    case app::SimCommand::Action::run:
      break;
  }
  app::SimOptions options = command->options;
  // Secured, the endoscope stream is SRTP too, keyed from the keystore
  // unless --srtp-key names a key (docs/security.md).
  if (options.security_keystore && options.video.enabled() && !options.video.srtp_key_file) {
    auto key = lapsurgie::devices::video::ensure_keystore_srtp_key(*options.security_keystore);
    if (!key) {
      std::cerr << kName << ": --security: " << key.error().message << "\n";
      return 1;
    }
    options.video.srtp_key_file = *key;
  }
  return run(options);
}
