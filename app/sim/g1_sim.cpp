#include "g1_sim.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "g1_sim_loop.hpp"
#include "lapsurgie/devices/dds/g1_link.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/task_event_publisher.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/teleop/loop_clock.hpp"
#include "shutdown_signal.hpp"
#include "sim_report.hpp"

namespace lapsurgie::app {
namespace {

namespace dds = devices::dds;
using teleop::Arm;

nlohmann::ordered_json g1_json(const sim::G1PatientSimulator& simulator, const std::string& placement,
                               std::uint64_t lowstate_published, const dds::G1LinkStatistics& link) {
  const sim::SimulatedG1Statistics& s = simulator.robot().statistics();
  nlohmann::ordered_json arms = nlohmann::ordered_json::object();
  for (Arm arm : teleop::kArms) {
    const robot::ArmVector q = simulator.robot().arm(arm);
    std::vector<double> hold;
    for (std::size_t j = 0; j < robot::g1::kArmJointCount; ++j) {
      hold.push_back(simulator.hold_posture()[robot::g1::arm_motor(arm, j)]);
    }
    arms[std::string(teleop::to_string(arm))] = {{"final_q_rad", std::vector<double>(q.data(), q.data() + 7)},
                                                 {"hold_q_rad", hold},
                                                 {"steps_refused", s.steps_refused[teleop::index_of(arm)]}};
  }
  return {{"placement", placement},
          {"robot_variant", simulator.robot().model().robot_name()},
          {"mode_machine", simulator.robot().mode_machine()},
          {"arm_sdk_received", s.commands_received},
          {"arm_sdk_crc_failed", s.commands_crc_failed},
          {"arm_sdk_refused", s.commands_refused},
          {"arm_sdk_taken", s.commands_taken},
          {"last_refusal", s.last_refusal},
          {"max_weight", s.max_weight},
          {"final_weight", simulator.robot().weight()},
          {"lowstate_published", lowstate_published},
          {"position_clamped", s.position_clamped},
          {"speed_clamped", s.speed_clamped},
          {"link", {{"arm_sdk_received", link.received},
                    {"lowstate_published", link.published},
                    {"matched_arm_sdk_writers", link.matched_writers},
                    {"matched_lowstate_readers", link.matched_readers}}},
          {"arms", arms}};
}

}  // namespace

int run_g1(const SimOptions& options, const SimInputs& inputs) {
  auto placement = options.g1.bridge_config ? robot::load_bridge_config(*options.g1.bridge_config)
                                            : Expected<robot::G1BridgeConfig>(robot::default_bridge_config());
  if (!placement) {
    std::cerr << kSimName << ": " << placement.error().message << "\n";
    return 1;
  }
  const std::filesystem::path urdf = options.g1.urdf_file ? std::filesystem::path(*options.g1.urdf_file)
                                                          : placement.value().urdf;
  auto model = urdf.empty() ? Expected<robot::G1Model>(robot::G1Model::shipped()) : robot::G1Model::load(urdf);
  if (!model) {
    std::cerr << kSimName << ": " << model.error().message << "\n";
    return 1;
  }
  if (!install_shutdown_handlers()) {
    std::perror("lapsurgie-sim: sigaction");
    return 1;
  }
  teleop::MonotonicClock clock;
  ArmSdkQueue arm_sdk;
  CommandMailbox jaw_commands;
  dds::DdsSettings robot_settings;
  robot_settings.domain_id = options.g1.robot_domain.value_or(options.domain);
  robot_settings.loopback_only = options.loopback_only;
  dds::G1RobotCallbacks robot_callbacks;
  robot_callbacks.on_arm_sdk = [&arm_sdk, &clock](const robot::g1::LowCmd& command, double /*wall*/) {
    arm_sdk.post(ReceivedArmSdk{command, clock.now()});
  };
  auto robot_link = dds::G1RobotLink::create(robot_settings, robot_callbacks);
  if (!robot_link) {
    std::cerr << kSimName << ": DDS (robot domain " << robot_settings.domain_id << "): " << robot_link.error().message
              << "\n";
    return 1;
  }
  dds::DdsSettings console_settings;
  console_settings.domain_id = options.domain;
  console_settings.loopback_only = options.loopback_only;
  console_settings.security_keystore = options.security_keystore.value_or("");
  console_settings.security_enclave = options.enclave;
  console_settings.base_frame = options.base_frame.value_or(placement.value().base_frame);  // tool/measured_cp
  dds::PatientSideCallbacks jaw_callbacks;
  jaw_callbacks.on_jaw = [&jaw_commands, &clock](Arm arm, double stamp, double jaw) {
    jaw_commands.post_jaw(arm, sim::JawCommand{clock.now(), stamp, jaw});
  };
  jaw_callbacks.on_rejected = [&jaw_commands](const std::string& topic, const std::string& problem) {
    jaw_commands.post_rejected(topic, problem);
  };
  dds::PatientSideTopics topics;
  topics.arms = false;  // lapsurgie-g1-bridge serves servo_cp, measured_* and operating_state
  auto jaw_link = dds::PatientSideLink::create(console_settings, jaw_callbacks, topics);
  if (!jaw_link) {
    std::cerr << kSimName << ": DDS: " << jaw_link.error().message << "\n";
    return 1;
  }
  // The task's events on the console's domain, as in main.cpp (docs/study.md).
  auto task_publisher = dds::TaskEventPublisher::create(console_settings);
  if (!task_publisher) {
    std::cerr << kSimName << ": DDS (task events): " << task_publisher.error().message
              << " (the task's events are not published; docs/security.md)\n";
  }

  const double t0 = clock.now();
  sim::SimulatorOptions simulator_options;
  sim::SimulatedG1Options robot_options;
  robot_options.tau = options.g1.joint_tau;
  auto created = sim::G1PatientSimulator::create(inputs.box, inputs.profile, model.value(), placement.value(),
                                                 simulator_options, robot_options, t0);
  if (!created) {
    std::cerr << kSimName << ": " << created.error().message << "\n";
    return 1;
  }
  sim::G1PatientSimulator simulator = std::move(created).value();
  G1SimLoop loop(simulator, *robot_link.value(), *jaw_link.value(), arm_sdk, jaw_commands, clock, options.rate);
  TaskEventRelay task_relay(task_publisher ? task_publisher.value().get() : nullptr, t0, options.quiet);
  auto created_video = endoscope_stream(options, inputs, loop.scene());
  if (!created_video) {
    std::cerr << kSimName << ": video: " << created_video.error().message << "\n";
    return 1;
  }
  std::unique_ptr<VideoStream> video = std::move(created_video).value();
  auto created_calib = calib_camera_stream(options, inputs.box, loop.scene());
  if (!created_calib) {
    std::cerr << kSimName << ": calibration camera: " << created_calib.error().message << "\n";
    return 1;
  }
  std::unique_ptr<VideoStream> calib = std::move(created_calib).value();
  if (!options.quiet) {
    std::ostringstream what;
    what << "Unitree G1 (" << model.value().robot_name() << ", mode_machine " << int{simulator.robot().mode_machine()}
         << ") on robot domain " << robot_settings.domain_id << ", jaws on domain " << options.domain
         << ", trainer box " << inputs.box.source << ", mounts of " << placement.value().source << ", "
         << options.rate << " Hz, joint lag " << options.g1.joint_tau * 1e3 << " ms"
         << (video ? ", endoscope video to port " + std::to_string(options.video.port) : std::string())
         << (calib ? ", calibration camera to port " + std::to_string(options.calib_camera.port) : std::string());
    print_sim_event(0.0, "start", what.str());
  }
  loop.start();
  if (video) video->start();
  if (calib) calib->start();
  bool video_failed = false;
  const auto print_events = [&] {
    for (const auto& event : loop.take_events()) {
      if (!options.quiet) print_sim_event(event.t - t0, event.name, event.message);
    }
    task_relay.relay(loop.take_task_events());
    for (const auto& text : jaw_commands.take_rejected()) {
      if (!options.quiet) print_sim_event(clock.now() - t0, "message_rejected", text);
    }
    for (VideoStream* stream : {video.get(), calib.get()}) {
      if (stream == nullptr) continue;
      if (auto failure = stream->take_failure()) {
        video_failed = true;
        print_sim_event(clock.now() - t0, "video_failed", stream->settings().name + ": " + *failure);
      }
    }
  };
  const std::string stop_reason = wait_for_stop(options, clock, t0, print_events);
  if (video) video->stop();
  if (calib) calib->stop();
  loop.stop();
  print_events();
  const double t_stop = clock.now();
  if (!options.quiet) {
    const auto& s = simulator.robot().statistics();
    std::ostringstream what;
    what << "after " << t_stop - t0 << " s (" << stop_reason << "): " << loop.statistics().cycles << " cycles, "
         << loop.statistics().missed_deadlines << " missed deadlines, " << loop.lowstate_published()
         << " rt/lowstate published, " << s.commands_received << " rt/arm_sdk received (" << s.commands_crc_failed
         << " bad CRC, " << s.commands_refused << " refused), weight " << simulator.robot().weight();
    print_sim_event(t_stop - t0, "stop", what.str());
  }
  if (options.report_file) {
    RunSummary summary;
    summary.options = &options;
    summary.trainer_source = inputs.box.source;
    summary.profile_source = inputs.profile_source;
    summary.duration = t_stop - t0;
    summary.stop_reason = stop_reason;
    summary.loop = &loop.statistics();
    summary.realtime = loop.realtime();
    summary.mailbox_dropped = jaw_commands.dropped() + arm_sdk.dropped();
    summary.link_rejected = jaw_link.value()->statistics().rejected;
    summary.base_frame = console_settings.base_frame;
    summary.second_writers_refused = jaw_link.value()->statistics().second_writers_refused;
    summary.second_writer_samples_dropped = jaw_link.value()->statistics().second_writer_samples_dropped;
    summary.video = video.get();
    summary.calib_camera = calib.get();
    summary.task = &task_relay.tally();
    if (task_publisher) summary.task_link = task_publisher.value()->statistics();
    nlohmann::ordered_json report = make_sim_report(simulator.patient(), summary);
    report["g1"] = g1_json(simulator, placement.value().source, loop.lowstate_published(),
                           robot_link.value()->statistics());
    const auto written = write_sim_report(report, *options.report_file);
    if (!written) {
      std::cerr << kSimName << ": " << written.error().message << "\n";
      return 1;
    }
  }
  return video_failed ? 1 : 0;
}

}  // namespace lapsurgie::app
