#include "headless.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "calibration_setup.hpp"
#include "demo_calibration.hpp"
#include "security_setup.hpp"
#include "session_setup.hpp"
#include "demo_patient_side.hpp"
#include "robot_bridge_report.hpp"
#include "video_monitor.hpp"
#include "journaling_control.hpp"
#include "periodic_stats.hpp"
#include "session_recording.hpp"
#include "video_setup.hpp"

namespace lapsurgie::app {
namespace {

std::atomic<bool> g_stop_requested{false};
std::atomic<bool> g_acknowledge_requested{false};

void request_stop(int /*signal*/) { g_stop_requested = true; }
void request_acknowledge(int /*signal*/) { g_acknowledge_requested = true; }

void install_signal_handlers(bool acknowledge_on_sigusr1) {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  if (acknowledge_on_sigusr1) {
    action.sa_handler = request_acknowledge;
    sigaction(SIGUSR1, &action, nullptr);
  }
}

void print_event(const teleop::Event& event, double t0) {
  std::fprintf(stderr, "lapsurgie-console: %9.3f s %-5s %s: %s\n", event.t - t0,
               event.arm ? std::string(teleop::to_string(*event.arm)).c_str() : "both",
               event.name.c_str(), event.message.c_str());
}

}  // namespace

int run_headless(const HeadlessOptions& options) {
  const SessionArguments& arguments = options.session;
  auto memory = SessionRecording::open(arguments.journal_file);
  if (!memory) {
    std::cerr << "lapsurgie-console: journal: " << memory.error().message << "\n";
    return 1;
  }
  SessionRecording& recording = *memory.value();
  std::cerr << "lapsurgie-console: journal: " << recording.journal().file().string() << "\n";
  recording.journal_session_start(arguments.command_line, master_spec(arguments), arguments.demo);
  auto config = arguments.config_file ? teleop::load_config(*arguments.config_file)
                                      : Expected<teleop::TeleopConfig>(teleop::default_config());
  if (!config) {
    std::cerr << "lapsurgie-console: " << config.error().message << "\n";
    recording.journal_line(recording::JournalKind::config, "config_refused", config.error().message);
    return 1;
  }
  devices::SessionOptions session_options = session_options_for(config.value(), arguments);
  const std::string master_name = master_spec(arguments);
  session_options.engage_policy = engage_policy_for(master_name, options.auto_engage);
  session_options.align_to_master = options.align_to_master;

  DemoCalibrationDirectory demo_directory;
  auto directory = arguments.demo && !arguments.calibration_dir ? demo_directory.create()
                                                                : calibration_directory(arguments, config.value());
  if (!directory) {
    std::cerr << "lapsurgie-console: " << directory.error().message << "\n";
    return 1;
  }
  const double max_age_s = config.value().calibration.max_age;
  const CalibrationOutcome calibration =
      judge_calibration(directory.value(), max_age_s, calibration::unix_millis_now());
  apply_to_options(calibration, session_options);
  print_calibration(directory.value(), calibration);

  // Before the master: a dVRK master joins the (secured) domain too.
  auto security = plan_security(arguments, session_options);
  if (!security) {
    std::cerr << "lapsurgie-console: " << security.error().message << "\n";
    return 1;
  }
  if (const std::string warning = security_warning(*security); !warning.empty()) {
    std::cerr << "lapsurgie-console: " << warning << "\n";
  } else {
    std::cerr << "lapsurgie-console: DDS-Security: enclave '" << security->enclave << "' of " << security->keystore
              << "\n";
  }
  auto master = make_master(master_name, session_options.config, session_options.dds, false);
  if (!master) {
    std::cerr << "lapsurgie-console: " << master.error().message << "\n";
    return 1;
  }
  auto video_plan = plan_video(config.value().video, arguments.video, arguments.demo);
  if (!video_plan) {
    std::cerr << "lapsurgie-console: " << video_plan.error().message << "\n";
    return 1;
  }
  if (security->secured) {  // SRTP, keyed from the keystore (docs/security.md)
    if (auto secured = secure_video_plan(video_plan.value(), security->keystore); !secured) {
      std::cerr << "lapsurgie-console: " << secured.error().message << "\n";
      return 1;
    }
  }
  const VideoSupervision video_supervision = supervise_video(*video_plan, session_options);
  DemoPatientSide simulator;  // before the session: it outlives it
  std::unique_ptr<DemoRcmCalibration> demo_rcm;
  if (arguments.demo) {
    auto calibration_camera = plan_demo_calibration_camera();
    if (!calibration_camera) {
      std::cerr << "lapsurgie-console: " << calibration_camera.error().message << "\n";
      return 1;
    }
    std::vector<std::string> simulator_arguments = video_plan->simulator_arguments();
    simulator_arguments.insert(simulator_arguments.end(), calibration_camera->simulator_arguments.begin(),
                               calibration_camera->simulator_arguments.end());
    const std::vector<std::string> security_words = patient_side_security_arguments(*security);
    simulator_arguments.insert(simulator_arguments.end(), security_words.begin(), security_words.end());
    if (auto started = simulator.start(session_options.dds.domain_id, arguments.robot_g1, simulator_arguments,
                                       security_words);
        !started) {
      std::cerr << "lapsurgie-console: " << started.error().message << "\n";
      return 1;
    }
    std::cerr << "lapsurgie-console: demo: " << simulator.describe() << "\n";
    auto rcm = DemoRcmCalibration::start(config.value().calibration, calibration_camera->port, directory.value());
    if (!rcm) {
      std::cerr << "lapsurgie-console: demo RCM calibration: " << rcm.error().message << "\n";
      return 1;
    }
    demo_rcm = std::move(rcm).value();
    std::cerr << "lapsurgie-console: demo: calibrating the RCMs from the simulator's calibration camera (UDP "
              << calibration_camera->port << ")\n";
  }
  auto created = devices::TeleopSession::create(std::move(session_options), std::move(std::move(master).value().input));
  if (!created) {
    std::cerr << "lapsurgie-console: " << created.error().message << "\n";
    return 1;
  }
  devices::TeleopSession& session = *created.value();
  recording.journal_config(config_in_use(arguments.config_file), session.options().config);
  recording.journal_session_calibration(session.options());
  recording.attach(session, master_name == "dvrk");
  JournalingControl control(session, recording);
  // After the session, so that it goes first: each decoded frame is its
  // video heartbeat (headless, decoded is presented: there is no screen).
  std::unique_ptr<VideoMonitor> video;
  if (video_plan->enabled) {
    auto started = VideoMonitor::start(*video_plan, !options.quiet, [&session] { session.frame_presented(); },
                                       [&recording](const devices::video::StereoFrame& frame) {
                                         recording.on_video_frame(frame);
                                       });
    if (!started) {
      std::cerr << "lapsurgie-console: video (" << video_plan->describe() << "): " << started.error().message << "\n";
      return 1;
    }
    video = std::move(started).value();
    std::cerr << "lapsurgie-console: video: " << video_plan->describe() << "\n";
    recording.set_video_hooks({[&video](const std::string& file) { return video->start_recording(file); },
                               [&video] { video->stop_recording(); },
                               [&video] { return video->recording_file(); }});
  }
  if (const std::string warning = video_supervision_warning(video_supervision); !warning.empty()) {
    std::cerr << "lapsurgie-console: " << warning << "\n";
  }
  std::cerr << "lapsurgie-console: " << describe_operator_inputs(session.options()) << "\n";
  install_signal_handlers(options.acknowledge_on_sigusr1);
  if (arguments.record_dir) {  // before the first cycle: the bag holds the whole session
    auto recording_started = recording.start_recording(*arguments.record_dir);
    if (!recording_started) {
      std::cerr << "lapsurgie-console: --record: " << recording_started.error().message << "\n";
      return 1;
    }
    std::cerr << "lapsurgie-console: recording to " << recording_started.value().string() << "\n";
  }
  if (auto started = session.start(); !started) {
    std::cerr << "lapsurgie-console: " << started.error().message << "\n";
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  const double t0 = session.telemetry().latest() ? session.telemetry().latest()->t : 0.0;
  std::cerr << "lapsurgie-console: headless on DDS domain " << session.options().dds.domain_id << ", "
            << session.master().describe() << ", loop " << session.options().config.loop_rate
            << " Hz" << (options.run_for_s ? ", for " + std::to_string(*options.run_for_s) + " s" : "")
            << "\n";
  if (const auto warning = realtime_warning(session)) std::cerr << "lapsurgie-console: " << *warning << "\n";
  auto on_event = [&](const teleop::Event& event) {
    if (!options.quiet) print_event(event, t0);
  };
  std::string recording_stop_seen;
  CalibrationWatcher watcher(directory.value(), max_age_s, calibration, config.value().base_T_cam,
                             [](const std::string& line) { std::cerr << "lapsurgie-console: calibration " << line << "\n"; });
  std::string demo_rcm_outcome;
  std::string bridge_seen;
  std::optional<PeriodicStats> stats;
  if (options.stats_every_s) {
    stats.emplace(*options.stats_every_s, session,
                  video ? std::function<nlohmann::json()>([&video] { return video->report(); })
                        : std::function<nlohmann::json()>());
  }
  while (!g_stop_requested) {
    if (g_acknowledge_requested.exchange(false)) {
      std::cerr << "lapsurgie-console: SIGUSR1: acknowledge\n";
      control.acknowledge();  // journalled as the operator's
    }
    control.poll(on_event);
    if (stats) stats->poll(std::cout);
    recording.poll();
    if (const std::string why = recording.stopped_reason(); !why.empty() && why != recording_stop_seen) {
      recording_stop_seen = why;
      std::cerr << "lapsurgie-console: " << why << "\n";  // teleoperation goes on
    }
    if (const auto bridge = session.bridge_state(); bridge && !options.quiet) {
      if (const std::string line = describe_bridge_change(bridge->state, bridge_seen); !line.empty()) {
        std::cerr << "lapsurgie-console: " << line << "\n";
      }
    }
    bool calibration_changed = false;
    if (demo_rcm) {
      if (auto outcome = demo_rcm->poll()) {
        demo_rcm_outcome = *outcome ? outcome->value() : "failed: " + outcome->error().message;
        std::cerr << "lapsurgie-console: demo: " << demo_rcm_outcome << "\n";
        calibration_changed = true;
        demo_rcm.reset();
      }
    }
    watcher.poll(control, calibration_changed);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.run_for_s && elapsed >= *options.run_for_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (const auto status = recording.recorder_status()) {
    std::cerr << "lapsurgie-console: " << describe_recording(*status) << "\n";
  }
  session.stop();  // first: the recorder then takes the loop's last cycles and samples too
  recording.stop_recording("the session ended");
  if (video) video->stop();
  const devices::SessionReport report = session.report();
  std::cout << "lapsurgie-console: " << report.loop.cycles << " cycles, "
            << report.observations.arms[0].published + report.observations.arms[1].published
            << " commands published, " << report.loop.missed_deadlines << " missed deadlines, "
            << report.events.size() << " events\n";
  if (video) {
    const nlohmann::json figures = video->report();
    std::ostringstream latency;  // 0.1 ms bins: one decimal, not the double's shortest form
    latency << std::fixed << std::setprecision(1) << "p50 " << figures["glass_to_glass"]["p50_ms"].get<double>()
            << " ms p99 " << figures["glass_to_glass"]["p99_ms"].get<double>() << " ms";
    std::cout << "lapsurgie-console: video: " << figures["presented"] << " frames decoded, " << figures["dropped"]
              << " dropped, glass-to-glass " << latency.str() << "\n";
  }
  if (arguments.report_file) {
    nlohmann::json document = nlohmann::json::parse(devices::to_json(report));
    if (video) document["video"] = video->report();
    document["video_supervision"] = video_supervision_json(video_supervision);
    document["security"] = security_json(*security);
    document["calibration"] = calibration_report(watcher, demo_rcm_outcome);
    document["robot_bridge"] = robot_bridge_json(session.bridge_state());
    // replace: peer text is sanitised at the devices edge; this is the last line of defence.
    const std::string text = document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    if (const auto written = io::write_file_atomically(*arguments.report_file, text); !written) {
      std::cerr << "lapsurgie-console: report not written: " << written.error().message << "\n";
      return 1;
    }
  }
  recording.journal_session_end(std::to_string(report.loop.cycles) + " cycles");
  return 0;
}

}  // namespace lapsurgie::app
