// lapsurgie-g1-bridge: the console's task-space commands to a Unitree G1's
// joints (docs/g1.md). The composition root: options and configuration, the
// URDF, the controller, the two DDS links (console domain, robot domain),
// the loop thread, an orderly release on SIGINT/SIGTERM or --run-for, the report.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "../sim/shutdown_signal.hpp"
#include "bridge_loop.hpp"
#include "bridge_mailbox.hpp"
#include "bridge_options.hpp"
#include "bridge_report.hpp"
#include "lapsurgie/build_info.hpp"
#include "lapsurgie/devices/dds/g1_link.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/runtime_info.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/robot/g1_bridge_config.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"
#include "lapsurgie/teleop/loop_clock.hpp"

namespace {

namespace app = lapsurgie::app;
namespace dds = lapsurgie::devices::dds;
namespace robot = lapsurgie::robot;
using lapsurgie::teleop::Arm;

constexpr const char* kName = "lapsurgie-g1-bridge";
constexpr std::size_t kKeptEvents = 2000;

void print_event(const lapsurgie::teleop::Event& event, double t0) {
  std::ostringstream line;
  line << kName << ": [" << std::fixed << std::setprecision(3) << std::setw(8) << event.t - t0 << " s] "
       << (event.arm ? std::string(lapsurgie::teleop::to_string(*event.arm)) + " " : std::string()) << event.name
       << ": " << event.message << '\n';
  std::cerr << line.str();
}

lapsurgie::Expected<robot::G1BridgeConfig> configuration(const app::BridgeOptions& options) {
  auto config = options.config_file ? robot::load_bridge_config(*options.config_file)
                                    : lapsurgie::Expected<robot::G1BridgeConfig>(robot::default_bridge_config());
  if (!config) return config;
  robot::G1BridgeConfig c = config.value();
  if (options.urdf) c.urdf = *options.urdf;
  if (options.console_domain) c.console_domain = *options.console_domain;
  if (options.robot_domain) c.robot_domain = *options.robot_domain;
  if (options.loopback_only) c.loopback_only = true;
  if (options.base_frame) c.base_frame = *options.base_frame;
  return c;
}

int run(const app::BridgeOptions& options) {
  auto config = configuration(options);
  if (!config) {
    std::cerr << kName << ": " << config.error().message << "\n";
    return 1;
  }
  const robot::G1BridgeConfig& c = config.value();
  auto model = c.urdf.empty() ? lapsurgie::Expected<robot::G1Model>(robot::G1Model::shipped())
                              : robot::G1Model::load(c.urdf);
  if (!model) {
    std::cerr << kName << ": " << model.error().message << "\n";
    return 1;
  }
  auto controller = robot::G1BridgeController::create(c, model.value());
  if (!controller) {
    std::cerr << kName << ": " << controller.error().message << "\n";
    return 1;
  }
  if (!app::install_shutdown_handlers()) {
    std::perror("lapsurgie-g1-bridge: sigaction");
    return 1;
  }
  lapsurgie::teleop::MonotonicClock clock;
  app::BridgeMailbox mailbox;  // before the links: their callbacks post into it

  dds::DdsSettings console_settings;
  console_settings.domain_id = c.console_domain;
  console_settings.loopback_only = c.loopback_only;
  // The console's side secured (docs/security.md); the G1's rt/* stays plain.
  console_settings.security_keystore = options.security_keystore.value_or("");
  console_settings.security_enclave = options.enclave;
  console_settings.base_frame = c.base_frame;
  dds::PatientSideCallbacks console_callbacks;
  console_callbacks.on_servo_cp = [&mailbox, &clock](Arm arm, const dds::ServoCommand& received) {
    app::ReceivedServo servo;
    servo.arm = arm;
    servo.target.t = clock.now();
    servo.target.frame_id = received.pose.frame_id;
    servo.target.base_p_ee = received.pose.position;
    servo.target.q_xyzw = received.pose.quaternion_xyzw;
    servo.stamp = received.pose.stamp();
    mailbox.servo.post(std::move(servo));
  };
  console_callbacks.on_bridge_request = [&mailbox](const std::string& request) { mailbox.requests.post(request); };
  // A second console's writer refused, a console state that cannot be read (DDS thread).
  console_callbacks.on_rejected = [&mailbox](const std::string& topic, const std::string& problem) {
    mailbox.rejected.post(topic + ": " + problem);
  };
  dds::PatientSideTopics topics;
  topics.jaws = false;  // the servo fingers are not the G1's
  topics.bridge = true;
  auto console = dds::PatientSideLink::create(console_settings, console_callbacks, topics);
  if (!console) {
    std::cerr << kName << ": DDS (console domain " << c.console_domain << "): " << console.error().message << "\n";
    return 1;
  }
  dds::DdsSettings robot_settings;
  robot_settings.domain_id = c.robot_domain;
  robot_settings.loopback_only = c.loopback_only;
  dds::G1CommandCallbacks robot_callbacks;
  robot_callbacks.on_lowstate = [&mailbox, &clock](const robot::g1::LowState& state, double /*wall*/) {
    mailbox.lowstate.post(app::ReceivedLowState{state, clock.now()});
  };
  auto robot_link = dds::G1CommandLink::create(robot_settings, robot_callbacks);
  if (!robot_link) {
    std::cerr << kName << ": DDS (robot domain " << c.robot_domain << "): " << robot_link.error().message << "\n";
    return 1;
  }

  const double t0 = clock.now();
  app::BridgeLoop loop(controller.value(), model.value(), *console.value(), *robot_link.value(), mailbox, clock);
  if (!options.quiet) {
    std::cerr << kName << ": console domain " << c.console_domain << ", robot domain " << c.robot_domain << ", "
              << c.rate_hz << " Hz, configuration " << c.source << ", URDF " << model.value().source() << " ("
              << model.value().robot_name() << "), rt/arm_sdk only; waiting for rt/lowstate\n";
  }
  loop.start();
  std::vector<lapsurgie::teleop::Event> kept;
  std::vector<std::string> rejected;
  const auto handle_events = [&] {
    for (auto& event : loop.take_events()) {
      if (!options.quiet) print_event(event, t0);
      if (kept.size() < kKeptEvents) kept.push_back(std::move(event));
    }
    if (!mailbox.rejected.take(rejected)) return;  // a poster holds it: next time
    for (std::string& text : rejected) {
      lapsurgie::teleop::Event event;
      event.t = clock.now();
      event.name = "message_rejected";
      event.message = std::move(text);
      if (!options.quiet) print_event(event, t0);
      if (kept.size() < kKeptEvents) kept.push_back(std::move(event));
    }
    rejected.clear();
  };
  std::string stop_reason = "run-for";
  while (!loop.finished()) {
    if (app::shutdown_requested()) stop_reason = app::shutdown_signal() == SIGTERM ? "SIGTERM" : "SIGINT";
    if (app::shutdown_requested() || (options.run_for && clock.now() - t0 >= *options.run_for)) {
      loop.request_shutdown();  // the arms are released over release_ramp_s, then the loop ends
    }
    handle_events();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  loop.stop();
  handle_events();
  if (!options.quiet) {
    std::cerr << kName << ": stopped (" << stop_reason << ") after " << clock.now() - t0 << " s, "
              << loop.statistics().arm_sdk_published << " rt/arm_sdk samples, "
              << loop.loop_statistics().missed_deadlines << " missed deadlines\n";
  }
  if (options.report_file) {
    app::BridgeRun run_info;
    run_info.controller = &controller.value();
    run_info.model = &model.value();
    run_info.loop = &loop;
    run_info.t0 = t0;
    run_info.duration = clock.now() - t0;
    run_info.stop_reason = stop_reason;
    run_info.mailbox_dropped = mailbox.dropped();
    run_info.robot_link = robot_link.value()->statistics();
    run_info.console_link = console.value()->statistics();
    run_info.console_domain = c.console_domain;
    run_info.robot_domain = c.robot_domain;
    run_info.events = std::move(kept);
    const auto written = app::write_bridge_report(app::make_bridge_report(run_info), *options.report_file);
    if (!written) {
      std::cerr << kName << ": " << written.error().message << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto command = app::parse_bridge_arguments(argc, argv);
  if (!command) {
    std::cerr << kName << ": " << command.error().message << "\n" << app::bridge_usage();
    return 2;
  }
  switch (command->action) {
    case app::BridgeCommand::Action::help:
      std::cout << app::bridge_usage();
      return 0;
    case app::BridgeCommand::Action::version:
      std::cout << lapsurgie::describe(lapsurgie::core_build_info()) << ", Fast DDS "
                << lapsurgie::devices::device_stack_info().fastdds_version << "\n";
      return 0;
    case app::BridgeCommand::Action::run:
      break;
  }
  return run(command->options);
}
