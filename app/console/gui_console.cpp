#include "gui_console.hpp"

#include <QApplication>
#include <QGuiApplication>
#include <QScreen>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "lapsurgie/devices/session_report.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/preferences.hpp"
#include "lapsurgie/ui/settings_dialog.hpp"
#include "console_application.hpp"
#include "gui_calibration.hpp"
#include "gui_recording.hpp"
#include "journaling_control.hpp"
#include "session_recording.hpp"
#include "gui_study.hpp"
#include "gui_video.hpp"
#include "security_setup.hpp"
#include "session_setup.hpp"
#include "demo_patient_side.hpp"
#include "robot_bridge_report.hpp"
#include "window_screenshot.hpp"

namespace lapsurgie::app {
namespace {

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// The configuration document the console runs with: its text, where it
/// came from (for messages and the settings dialog) and the parsed config.
struct ConfigurationSource {
  std::string json_text;
  std::string file;  ///< "" for the shipped default
  std::optional<teleop::TeleopConfig> config;
  QString problem;  ///< why there is no config, for the notice
};

ConfigurationSource load_configuration(const GuiOptions& options) {
  ConfigurationSource source;
  if (options.session.demo && !options.session.config_file) {
    source.json_text = std::string(teleop::shipped_config_json());
    source.config = teleop::default_config();
    return source;
  }
  source.file = options.session.config_file ? *options.session.config_file : QFile::encodeName(ui::user_config_path()).toStdString();
  if (!options.session.config_file && !QFileInfo::exists(QString::fromStdString(source.file))) {
    source.problem = QObject::tr("No console configuration at %1, so no session is running. "
                                 "File → Settings… creates one from the shipped default (the simulator's "
                                 "trainer box); or try the demo: lapsurgie-console --demo")
                         .arg(QString::fromStdString(source.file));
    source.json_text = std::string(teleop::shipped_config_json());
    return source;
  }
  auto text = io::read_text_file(source.file);
  if (!text) {
    source.problem = QString::fromStdString(text.error().message);
    return source;
  }
  source.json_text = text.value();
  auto parsed = teleop::load_config(source.file);
  if (!parsed) {
    source.problem = QObject::tr("Configuration refused, no session is running: %1")
                         .arg(QString::fromStdString(parsed.error().message));
    return source;
  }
  source.config = std::move(parsed).value();
  return source;
}

/// A red line in the status bar for the whole session: what is off that
/// the operator must know about (video supervision, an unsecured link).
void add_warning_banner(ui::MainWindow& window, const QString& object_name, const QString& text) {
  auto* banner = new QLabel(text, &window);
  banner->setObjectName(object_name);
  banner->setStyleSheet(QStringLiteral("QLabel { background: #b00020; color: white; font-weight: bold; "
                                       "padding: 4px; }"));
  window.statusBar()->addPermanentWidget(banner);
}

/// False (with the reason printed) when the report could not be written.
bool write_report(const std::string& file, const devices::SessionReport& report, double gui_cpu_s, double wall_s,
                  nlohmann::json video, nlohmann::json calibration, nlohmann::json robot_bridge,
                  nlohmann::json video_supervision, nlohmann::json security) {
  nlohmann::json document = nlohmann::json::parse(devices::to_json(report));
  document["security"] = std::move(security);
  document["robot_bridge"] = std::move(robot_bridge);
  document["video_supervision"] = std::move(video_supervision);
  if (!video.is_null()) document["video"] = std::move(video);
  if (!calibration.is_null()) document["calibration"] = std::move(calibration);
  document["gui"] = {{"thread_cpu_s", gui_cpu_s},
                     {"wall_s", wall_s},
                     {"thread_cpu_share_of_core", wall_s > 0.0 ? gui_cpu_s / wall_s : 0.0}};
  // replace: peer text is sanitised at the devices edge; this is the last line of defence.
  const std::string text = document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (const auto written = io::write_file_atomically(file, text); !written) {
    std::cerr << "lapsurgie-console: report not written: " << written.error().message << "\n";
    return false;
  }
  return true;
}

/// File → Settings…: edit, validate with the loader's rules, save to the
/// user's file and apply the console preferences at once.
void open_settings(ui::MainWindow& window, const ConfigurationSource& source, ui::Preferences& preferences,
                   GuiVideo& video) {
  const QString name = source.file.empty() ? QStringLiteral("shipped default") : QString::fromStdString(source.file);
  const std::filesystem::path base_dir =
      source.file.empty() ? std::filesystem::current_path() : std::filesystem::path(source.file).parent_path();
  ui::SettingsDialog dialog(source.json_text, name, base_dir, preferences, &window);
  if (dialog.exec() != QDialog::Accepted) return;
  preferences = dialog.preferences();
  QSettings settings;
  preferences.save(settings);
  if (window.console_panels()) window.console_panels()->apply_preferences(preferences);
  video.apply_preferences(preferences);
  const QString target = source.file.empty() ? ui::user_config_path() : QString::fromStdString(source.file);
  if (auto saved = ui::save_user_configuration(target, dialog.configJson()); !saved) {
    QMessageBox::warning(&window, QObject::tr("Settings not saved"), QString::fromStdString(saved.error().message));
    return;
  }
  window.statusBar()->showMessage(
      QObject::tr("Saved %1: the configuration takes effect when the console starts again.").arg(target));
}

}  // namespace

int run_gui(const GuiOptions& options) {
  if (options.review_dir) return run_review(*options.review_dir, options.quit_after_s, options.screenshot_dir);
  auto memory = SessionRecording::open(options.session.journal_file);
  if (!memory) {
    std::cerr << "lapsurgie-console: journal: " << memory.error().message << "\n";
    return 1;
  }
  SessionRecording& recording = *memory.value();
  recording.journal_session_start(options.session.command_line, master_spec(options.session), options.session.demo);
  QString preferences_warning;
  QSettings settings;
  ui::Preferences preferences = ui::Preferences::load(settings, &preferences_warning);
  if (!preferences_warning.isEmpty()) std::cerr << "lapsurgie-console: " << preferences_warning.toStdString() << "\n";

  // Declared before the window: the window and its panels (which hold the
  // session's ConsoleControl) go first, the session next, the simulator last.
  DemoPatientSide simulator;
  std::unique_ptr<GuiCalibration> calibration;  // its demo directory outlives the session
  std::unique_ptr<devices::TeleopSession> session;
  std::unique_ptr<JournalingControl> control;  // the panels' ConsoleControl: outlives the window
  ui::InstrumentPanelController instrument(options.profile);
  ui::MainWindow window(instrument);
  window.resize(1440, 900);

  const ConfigurationSource source = load_configuration(options);
  // Video runs with or without a session (a technician checks the cameras).
  auto video_plan = plan_video(source.config ? source.config->video : video::VideoConfig{}, options.session.video,
                               options.session.demo);
  if (!video_plan) {
    std::cerr << "lapsurgie-console: " << video_plan.error().message << "\n";
    return 2;
  }
  ui::ConsolePanels* panels = nullptr;
  std::optional<VideoSupervision> video_supervision;  // with a session
  std::optional<SecurityPlan> security;              // with a session
  if (source.config) {
    devices::SessionOptions session_options = session_options_for(*source.config, options.session);
    // The demo plays the operator too: an arm the supervisor disengaged (a
    // stale master on a busy machine) is asked to engage again once it
    // could, as the headless demo does. Faults still wait for Acknowledge.
    // Otherwise the person at the console asks (buttons, dVRK's teleop enable).
    session_options.engage_policy =
        options.session.demo ? devices::EngagePolicy::whenever_ready : devices::EngagePolicy::on_request;
    video_supervision = supervise_video(*video_plan, session_options);
    auto prepared = GuiCalibration::prepare(options.session, *source.config);
    if (!prepared) {
      std::cerr << "lapsurgie-console: " << prepared.error().message << "\n";
      return 1;
    }
    calibration = std::move(prepared).value();
    calibration->apply_to(session_options);
    auto planned_security = plan_security(options.session, session_options);
    if (!planned_security) {
      std::cerr << "lapsurgie-console: " << planned_security.error().message << "\n";
      return 1;
    }
    security = std::move(planned_security).value();
    if (security->secured) {  // SRTP, keyed from the keystore (docs/security.md)
      if (auto secured = secure_video_plan(video_plan.value(), security->keystore); !secured) {
        std::cerr << "lapsurgie-console: " << secured.error().message << "\n";
        return 1;
      }
    }
    auto master = make_master(master_spec(options.session), session_options.config, session_options.dds, true);
    if (!master) {
      std::cerr << "lapsurgie-console: " << master.error().message << "\n";
      return 1;
    }
    if (options.session.demo) {
      std::vector<std::string> simulator_arguments = video_plan->simulator_arguments();
      simulator_arguments.insert(simulator_arguments.end(), calibration->simulator_arguments().begin(),
                                 calibration->simulator_arguments().end());
      const std::vector<std::string> security_words = patient_side_security_arguments(*security);
      simulator_arguments.insert(simulator_arguments.end(), security_words.begin(), security_words.end());
      if (auto started = simulator.start(session_options.dds.domain_id, options.session.robot_g1,
                                         simulator_arguments, security_words);
          !started) {
        std::cerr << "lapsurgie-console: " << started.error().message << "\n";
        return 1;
      }
      std::cerr << "lapsurgie-console: demo: " << simulator.describe() << "\n";
    }
    MasterChoice chosen = std::move(master).value();
    auto created = devices::TeleopSession::create(std::move(session_options), std::move(chosen.input));
    if (!created) {
      std::cerr << "lapsurgie-console: " << created.error().message << "\n";
      return 1;
    }
    session = std::move(created).value();
    recording.journal_config({source.file.empty() ? "shipped" : source.file,
                              source.file.empty() ? std::filesystem::current_path()
                                                  : std::filesystem::absolute(source.file).parent_path(),
                              source.json_text},
                             session->options().config);
    recording.journal_session_calibration(session->options());
    recording.attach(*session, master_spec(options.session) == "dvrk");
    if (options.session.record_dir) {  // before the first cycle: the bag holds the whole session
      if (auto started = recording.start_recording(*options.session.record_dir); !started) {
        std::cerr << "lapsurgie-console: --record: " << started.error().message << "\n";
        return 1;
      }
    }
    control = std::make_unique<JournalingControl>(*session, recording);
    if (auto started = session->start(); !started) {
      std::cerr << "lapsurgie-console: " << started.error().message << "\n";
      return 1;
    }
    if (const auto warning = realtime_warning(*session)) std::cerr << "lapsurgie-console: " << *warning << "\n";
    panels = new ui::ConsolePanels(*control, preferences, chosen.hands, &window);
    QObject::connect(panels, &ui::ConsolePanels::internalError, &window, [&window](const QString& text) {
      window.show_notice(QObject::tr("Internal error, both arms hold (acknowledge faults to resume): %1").arg(text),
                         true);
    });
    if (ConsoleApplication* application = console_application()) {
      // The last boundary (notify): whatever escaped a handler.
      application->set_on_exception([&window, target = session.get()](const std::string& what) {
        target->report_internal_error(what);
        window.show_notice(QObject::tr("Internal error, both arms hold (acknowledge faults to resume): %1")
                               .arg(QString::fromStdString(what)),
                           true);
      });
    }
    if (const std::string warning = video_supervision_warning(*video_supervision); !warning.empty()) {
      std::cerr << "lapsurgie-console: " << warning << "\n";
      add_warning_banner(window, QStringLiteral("videoSupervisionOffBanner"),
                         QObject::tr("VIDEO SUPERVISION OFF: %1 — the instruments do not hold when the "
                                     "picture stops.")
                             .arg(QString::fromStdString(video_supervision->why)));
    }
    if (const std::string warning = security_warning(*security); !warning.empty()) {
      std::cerr << "lapsurgie-console: " << warning << "\n";
      add_warning_banner(window, QStringLiteral("unsecuredLinkBanner"),
                         QObject::tr("UNSECURED LINK: %1. Any computer on the DDS domain can command the "
                                     "robot or fake its state.")
                             .arg(QString::fromStdString(security->why_unsecured)));
    }
    window.attach_console(*panels);
    panels->start();
    const devices::LinkStatus status = session->link_status();
    const QString g1_note =
        options.session.robot_g1
            ? QObject::tr(" The robot is a simulated Unitree G1: lapsurgie-g1-bridge turns the console's wrist "
                          "commands into its joints (rt/arm_sdk on DDS domain %1); the Robot tab shows each arm's "
                          "joints against their limits.")
                  .arg(demo_robot_domain(status.domain_id))
            : QString();
    window.show_notice(
        options.session.demo
            ? QObject::tr("Demo: simulated patient side on private DDS domain %1. The arms engage once the demo has "
                          "calibrated their ports (a few seconds); a scripted master repeats a peg transfer; a fault "
                          "waits for Acknowledge faults. Pedal keys: operator present %2, clutch %3, camera %4; "
                          "Esc disengages both arms. HMD window: the surgeon's side-by-side view.")
                  .arg(status.domain_id)
                  .arg(preferences.operator_present_key.toString(), preferences.clutch_key.toString(),
                       preferences.camera_key.toString()) + g1_note
            : QObject::tr("Session on DDS domain %1 with %2.")
                  .arg(status.domain_id)
                  .arg(QString::fromStdString(status.master_description)),
        false);
  } else {
    window.show_notice(source.problem, true);
    std::cerr << "lapsurgie-console: " << source.problem.toStdString() << "\n";
  }
  GuiVideo video(*video_plan, preferences, window);
  if (panels && source.config) video.follow_session(*panels, *source.config);
  if (security) video.set_unsecured_link(!security->secured);
  if (calibration && session) calibration->attach(window, *session, video, control.get());
  const GuiRecording gui_recording(window, recording, video, session != nullptr);
  if (calibration && session && options.calibrate) calibration->open_wizard(*options.calibrate);
  const GuiStudy study(window, options.study_db, session ? &session->options().dds : nullptr,
                       session ? &recording : nullptr);
  ui::Preferences& live_preferences = preferences;
  QObject::connect(&window, &ui::MainWindow::settingsRequested, &window,
                   [&] { open_settings(window, source, live_preferences, video); });
  QTimer simulator_watch;
  if (options.session.demo) {
    QObject::connect(&simulator_watch, &QTimer::timeout, &window, [&] {
      if (auto ended = simulator.ended()) {
        window.show_notice(QObject::tr("The simulated patient side stopped (%1): the arms are disabled.")
                               .arg(QString::fromStdString(*ended)),
                           true);
        simulator_watch.stop();
      }
    });
    simulator_watch.start(500);
  }
  window.present();  // after the docks exist: the saved state names them
  // The demo shows the HMD window on its own where there is a second screen
  // (on a single screen it would cover the console: the preview's button opens it).
  const QList<QScreen*> screens = QGuiApplication::screens();
  if (options.session.demo && screens.size() > 1 && preferences.hmd_screen.isEmpty()) {
    ui::Preferences demo_preferences = preferences;
    for (QScreen* screen : screens) {
      if (screen != QGuiApplication::primaryScreen()) demo_preferences.hmd_screen = screen->name();
    }
    video.apply_preferences(demo_preferences);
  }
  if (options.open_hmd || (options.session.demo && screens.size() > 1)) video.open_hmd();

  WindowScreenshot* screenshot =
      options.screenshot_dir ? new WindowScreenshot(QString::fromStdString(*options.screenshot_dir), window, panels)
                             : nullptr;
  if (options.quit_after_s) {
    const auto delay = std::chrono::milliseconds(std::llround(*options.quit_after_s * 1000.0));
    QTimer::singleShot(delay, &window, [&window, screenshot] {
      if (screenshot) screenshot->take(QStringLiteral("the window closed before both arms were engaged for 2 s"));
      window.close();
    });
  }
  const double cpu_start = thread_cpu_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  const int exit_code = QApplication::exec();
  if (ConsoleApplication* application = console_application()) application->set_on_exception({});
  const double gui_cpu_s = thread_cpu_seconds() - cpu_start;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  bool report_written = true;
  if (session) {
    session->stop();  // first: the recorder then takes the loop's last cycles and samples too
    recording.stop_recording("the console closed");
    const devices::SessionReport report = session->report();
    std::cout << "lapsurgie-console: " << report.loop.cycles << " cycles, "
              << report.observations.arms[0].published + report.observations.arms[1].published
              << " commands published, " << report.events.size() << " events; GUI thread "
              << 100.0 * gui_cpu_s / std::max(wall_s, 1e-9) << " % of a core over " << wall_s << " s\n";
    if (options.session.report_file) {
      report_written = write_report(*options.session.report_file, report, gui_cpu_s, wall_s, video.report(),
                   calibration ? calibration->report() : nlohmann::json(), robot_bridge_json(session->bridge_state()),
                   video_supervision ? video_supervision_json(*video_supervision) : nlohmann::json(),
                   security ? security_json(*security) : nlohmann::json());
    }
  }
  simulator.stop();
  recording.journal_session_end(session ? "the console closed" : "the console closed (no session ran)");
  return exit_code == 0 && !report_written ? 1 : exit_code;
}

}  // namespace lapsurgie::app
