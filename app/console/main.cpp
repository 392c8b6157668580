// lapsurgie-console: the surgeon console. This file only composes: it reads
// the options, loads the instrument profile and builds the window.
#include <QApplication>
#include <QCommandLineParser>
#include <QFile>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <variant>

#include "console_application.hpp"
#include "gui_console.hpp"
#include "headless.hpp"
#include "lapsurgie/build_info.hpp"
#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/ui/about_dialog.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"

namespace {

namespace kin = lapsurgie::kinematics;

constexpr int kUsageError = 2;    // as lapsurgie-kin
constexpr int kProfileError = 1;

const QCommandLineOption kProfileOption(
    QStringLiteral("profile"),
    QStringLiteral("Instrument profile (JSON). Default: the shipped ArtiSential profile."),
    QStringLiteral("FILE"));
const QCommandLineOption kQuitAfterOption(
    QStringLiteral("quit-after"),
    QStringLiteral("Close the window after SECONDS (for smoke runs)."), QStringLiteral("SECONDS"));
// Headless: the teleoperation session without a window (issue 4).
const QCommandLineOption kHeadlessOption(
    QStringLiteral("headless"),
    QStringLiteral("Run the teleoperation loop without a window: DDS robot link, a master, a report."));
const QCommandLineOption kDemoOption(
    QStringLiteral("demo"),
    QStringLiteral("The embedded demo: starts lapsurgie-sim on a private DDS domain of this machine and plays a "
                   "peg transfer with clutching on the shipped configuration."));
const QCommandLineOption kMasterOption(
    QStringLiteral("master"),
    QStringLiteral("Master input: 'dvrk' (over DDS), 'script:FILE', 'demo' (the demo's peg transfer) or, with a "
                   "window, 'interactive' (mouse and keyboard). Default: dvrk, or demo with --demo."),
    QStringLiteral("SPEC"));
const QCommandLineOption kConfigOption(
    QStringLiteral("config"), QStringLiteral("Console configuration (JSON). Default: the shipped one."),
    QStringLiteral("FILE"));
const QCommandLineOption kDomainOption(QStringLiteral("domain"),
                                       QStringLiteral("DDS domain id (overrides the configuration)."),
                                       QStringLiteral("ID"));
const QCommandLineOption kLoopRateOption(QStringLiteral("loop-rate"),
                                         QStringLiteral("Loop rate in Hz (overrides the configuration)."),
                                         QStringLiteral("HZ"));
const QCommandLineOption kRunForOption(QStringLiteral("run-for"),
                                       QStringLiteral("Headless: stop after SECONDS (default: on SIGINT/SIGTERM)."),
                                       QStringLiteral("SECONDS"));
const QCommandLineOption kReportOption(QStringLiteral("report"),
                                       QStringLiteral("Write the session report (JSON) to FILE at exit (with a window: plus the GUI thread's CPU "
                                                      "share), atomically: whole or not at all. A link, a device or a file in "
                                                      "/dev is refused at start; a failed write exits 1."),
                                       QStringLiteral("FILE"));
const QCommandLineOption kNoAutoEngageOption(
    QStringLiteral("no-auto-engage"),
    QStringLiteral("Headless, with a scripted or demo master: never request engage (by default the script plays the "
                   "operator and each arm is asked to engage whenever it can)."));
const QCommandLineOption kAutoEngageOption(
    QStringLiteral("auto-engage"),
    QStringLiteral("Headless, with --master dvrk: request engage once per arm, the first time it could engage. "
                   "HAZARD: engages as soon as the arms are ready, without a person at the pedals asking for it "
                   "(only the operator-present pedal is checked). Without it a dVRK console engages only on "
                   "/console/teleop/enable."));
const QCommandLineOption kFreeRunningOption(
    QStringLiteral("free-running-loop"),
    QStringLiteral("Headless: do not align the loop's phase to the master stream (for comparisons)."));
const QCommandLineOption kStatsEveryOption(
    QStringLiteral("stats-every"),
    QStringLiteral("Headless: print a JSON statistics line (loop lateness and misses, DDS and video counters) on "
                   "stdout every SECONDS."),
    QStringLiteral("SECONDS"));
const QCommandLineOption kAcknowledgeOnSigusr1Option(
    QStringLiteral("acknowledge-on-sigusr1"),
    QStringLiteral("Headless: SIGUSR1 acknowledges the faults, as the operator's button (for a scripted soak)."));
const QCommandLineOption kQuietOption(QStringLiteral("quiet"), QStringLiteral("Headless: do not print events."));
const QCommandLineOption kVersionOption(QStringLiteral("version"),
                                        QStringLiteral("Print the versions of every component."));

const QCommandLineOption kVideoOption(
    QStringLiteral("video"),
    QStringLiteral("Stereo video source: 'none', 'config' (the configuration's video section), 'test' (test "
                   "pattern), 'simulator', 'rtp:PORT' (RTP/H.264 side by side), 'v4l2:LEFT,RIGHT' (two cameras) or "
                   "'v4l2-sbs:DEVICE' (one side-by-side capture). Default: config, or the simulator's rendered "
                   "endoscope with --demo."),
    QStringLiteral("SPEC"));
const QCommandLineOption kCalibrationDirOption(
    QStringLiteral("calibration-dir"),
    QStringLiteral("Where the calibration files are (rcm.json, registration.json, intrinsics-*.json) and the "
                   "wizards save. Default: the configuration's calibration.directory, else "
                   "$XDG_DATA_HOME/lapsurgie-console/calibration; with --demo a new directory for this run."),
    QStringLiteral("DIR"));
const QCommandLineOption kCalibrateOption(
    QStringLiteral("calibrate"),
    QStringLiteral("Open a calibration wizard at start: 'intrinsics', 'rcm' or 'registration' (with --demo, once "
                   "the demo has calibrated its RCMs)."),
    QStringLiteral("WIZARD"));
const QCommandLineOption kRobotOption(
    QStringLiteral("robot"),
    QStringLiteral("With --demo, what plays the robot: 'sim' (default: lapsurgie-sim's task-space arms) or 'g1' "
                   "(lapsurgie-g1-bridge driving lapsurgie-sim as a Unitree G1 at the joint level, over rt/arm_sdk "
                   "and rt/lowstate on a second private domain)."),
    QStringLiteral("ROBOT"));
const QCommandLineOption kSecurityOption(
    QStringLiteral("security"),
    QStringLiteral("DDS-Security with this SROS2 keystore (lapsurgie-pki init), as its 'console' enclave: only "
                   "authenticated, permitted participants read or write the robot link, and the video is SRTP. "
                   "Overrides the configuration's security.keystore. --demo makes a private keystore itself."),
    QStringLiteral("KEYSTORE"));
const QCommandLineOption kInsecureOption(
    QStringLiteral("insecure"),
    QStringLiteral("Plain DDS without a keystore. HAZARD: any computer on the network can then command the robot "
                   "or fake the master; shown as UNSECURED LINK. A dVRK master refuses to start without "
                   "--security or this."));
const QCommandLineOption kScreenshotOption(
    QStringLiteral("screenshot"),
    QStringLiteral("Once both arms have been engaged for 2 s (or at --quit-after), write DIR/window.png, "
                   "DIR/hmd.png (with the HMD window open) and DIR/window.json (what is on screen and what "
                   "does not fit) for a review of the layout."),
    QStringLiteral("DIR"));
const QCommandLineOption kStudyDbOption(
    QStringLiteral("study-db"),
    QStringLiteral("Open this study database (SQLite; created if missing) in the Study menu's view (docs/study.md)."),
    QStringLiteral("FILE"));
const QCommandLineOption kRecordOption(
    QStringLiteral("record"),
    QStringLiteral("Record the session from its start into DIR, a rosbag2 directory (sqlite3) with the video beside "
                   "it (docs/recording.md); DIR must not exist or be empty."),
    QStringLiteral("DIR"));
const QCommandLineOption kJournalOption(
    QStringLiteral("journal"),
    QStringLiteral("The session journal (JSON lines, durable within 1 s). Default: "
                   "$XDG_STATE_HOME/lapsurgie/journal/session-DATE-TIME-PID.jsonl."),
    QStringLiteral("FILE"));
const QCommandLineOption kReviewOption(
    QStringLiteral("review"),
    QStringLiteral("Open the recording DIR for review, without a robot: plots, events and video on one timeline."),
    QStringLiteral("DIR"));
const QCommandLineOption kHmdOption(
    QStringLiteral("hmd"),
    QStringLiteral("Open the head-mounted display's window at start, on the screen and in the side-by-side mode "
                   "of the settings."));

struct Launch {
  kin::InstrumentProfile profile;
  std::optional<double> quit_after_s;
};

using lapsurgie::app::SessionArguments;

void add_options(QCommandLineParser& parser) {
  parser.setApplicationDescription(
      QStringLiteral("LapSurgie surgeon console for humanoid laparoscopy."));
  parser.addHelpOption();
  parser.addOption(kVersionOption);
  parser.addOption(kProfileOption);
  parser.addOption(kQuitAfterOption);
  for (const QCommandLineOption* option :
       {&kHeadlessOption, &kDemoOption, &kMasterOption, &kConfigOption, &kDomainOption, &kLoopRateOption,
        &kRunForOption, &kReportOption, &kNoAutoEngageOption, &kAutoEngageOption, &kFreeRunningOption, &kQuietOption,
        &kStatsEveryOption, &kAcknowledgeOnSigusr1Option,
        &kVideoOption, &kHmdOption, &kScreenshotOption, &kCalibrationDirOption, &kCalibrateOption, &kRobotOption, &kSecurityOption,
        &kInsecureOption, &kStudyDbOption, &kRecordOption, &kJournalOption, &kReviewOption}) {
    parser.addOption(*option);
  }
}

std::optional<double> number_option(const QCommandLineParser& parser, const QCommandLineOption& option,
                                    double low, double high, bool& bad) {
  if (!parser.isSet(option)) return std::nullopt;
  bool number = false;
  const double value = parser.value(option).toDouble(&number);
  if (!number || !std::isfinite(value) || value < low || value > high) {
    std::cerr << "lapsurgie-console: --" << option.names().constFirst().toStdString() << ": must be a number in ["
              << low << ", " << high << "] (got '" << parser.value(option).toStdString() << "')\n";
    bad = true;
  }
  return value;
}

std::optional<std::string> file_option(const QCommandLineParser& parser, const QCommandLineOption& option) {
  if (!parser.isSet(option)) return std::nullopt;
  return QFile::encodeName(parser.value(option)).toStdString();
}

// False (with a message printed) when a value is refused.
bool session_arguments(const QCommandLineParser& parser, SessionArguments& out) {
  out.demo = parser.isSet(kDemoOption);
  if (parser.isSet(kMasterOption)) out.master = parser.value(kMasterOption).toStdString();
  if (parser.isSet(kVideoOption)) out.video = parser.value(kVideoOption).toStdString();
  out.config_file = file_option(parser, kConfigOption);
  out.report_file = file_option(parser, kReportOption);
  out.calibration_dir = file_option(parser, kCalibrationDirOption);
  out.security_keystore = file_option(parser, kSecurityOption);
  out.insecure = parser.isSet(kInsecureOption);
  out.record_dir = file_option(parser, kRecordOption);
  out.journal_file = file_option(parser, kJournalOption);
  for (const QString& argument : QCoreApplication::arguments()) out.command_line.push_back(argument.toStdString());
  bool bad = false;
  if (out.security_keystore && out.insecure) {
    std::cerr << "lapsurgie-console: --security and --insecure: give one of them\n";
    bad = true;
  }
  // Refused now, not after the session: a report that cannot be written would be lost at the end.
  if (out.report_file) {
    if (const auto target = lapsurgie::io::check_atomic_target(*out.report_file); !target) {
      std::cerr << "lapsurgie-console: --report: " << target.error().message << "\n";
      bad = true;
    }
  }
  if (const auto domain = number_option(parser, kDomainOption, 0, 232, bad)) {
    if (*domain != std::floor(*domain)) {
      std::cerr << "lapsurgie-console: --domain: must be an integer in [0, 232]\n";
      bad = true;
    }
    out.domain_id = static_cast<int>(*domain);
  }
  out.loop_rate_hz = number_option(parser, kLoopRateOption, 100, 2000, bad);
  if (parser.isSet(kRobotOption)) {
    const std::string robot = parser.value(kRobotOption).toStdString();
    if (robot != "sim" && robot != "g1") {
      std::cerr << "lapsurgie-console: --robot: must be 'sim' or 'g1' (got '" << robot << "')\n";
      bad = true;
    } else if (!out.demo) {
      std::cerr << "lapsurgie-console: --robot: only with --demo (a real G1 runs its own lapsurgie-g1-bridge)\n";
      bad = true;
    }
    out.robot_g1 = robot == "g1";
  }
  return !bad;
}

// Headless runs need no display: answered before any QApplication exists.
int run_headless(const QCommandLineParser& parser) {
  lapsurgie::app::HeadlessOptions options;
  bool bad = !session_arguments(parser, options.session);
  options.run_for_s = number_option(parser, kRunForOption, 0, 1e7, bad);
  options.stats_every_s = number_option(parser, kStatsEveryOption, 0.1, 3600, bad);
  options.acknowledge_on_sigusr1 = parser.isSet(kAcknowledgeOnSigusr1Option);
  if (bad) return kUsageError;
  if (parser.isSet(kAutoEngageOption) && parser.isSet(kNoAutoEngageOption)) {
    std::cerr << "lapsurgie-console: --auto-engage and --no-auto-engage: give one of them\n";
    return kUsageError;
  }
  if (parser.isSet(kAutoEngageOption)) options.auto_engage = true;
  if (parser.isSet(kNoAutoEngageOption)) options.auto_engage = false;
  options.quiet = parser.isSet(kQuietOption);
  options.align_to_master = !parser.isSet(kFreeRunningOption);
  return lapsurgie::app::run_headless(options);
}

// Qt's GUI options are single-dash words (-platform, -style …); ours are not.
bool has_qt_gui_option(const QStringList& arguments) {
  return std::any_of(arguments.begin() + 1, arguments.end(), [](const QString& argument) {
    return argument.size() > 2 && argument.startsWith(QLatin1Char('-')) &&
           !argument.startsWith(QLatin1String("--"));
  });
}

int usage_error(const QCommandLineParser& parser) {
  std::cerr << "lapsurgie-console: " << parser.errorText().toStdString() << " (see --help)\n";
  return kUsageError;
}

// Either an exit code (answered or refused) or what to launch with.
std::variant<int, Launch> prepare(const QCommandLineParser& parser) {
  if (parser.isSet(QStringLiteral("help"))) {
    std::cout << parser.helpText().toStdString();
    return 0;
  }
  if (parser.isSet(kVersionOption)) {
    std::cout << "lapsurgie-console\n"
              << lapsurgie::ui::AboutDialog::version_report().toStdString() << "\n";
    return 0;
  }
  if (!parser.positionalArguments().isEmpty()) {
    std::cerr << "lapsurgie-console: unexpected argument '"
              << parser.positionalArguments().constFirst().toStdString() << "' (see --help)\n";
    return kUsageError;
  }
  Launch launch;
  if (parser.isSet(kQuitAfterOption)) {
    bool number = false;
    const double seconds = parser.value(kQuitAfterOption).toDouble(&number);
    if (!number || !std::isfinite(seconds) || seconds < 0.0) {
      std::cerr << "lapsurgie-console: --quit-after: must be a number of seconds >= 0 (got '"
                << parser.value(kQuitAfterOption).toStdString() << "')\n";
      return kUsageError;
    }
    launch.quit_after_s = seconds;
  }
  if (parser.isSet(kProfileOption)) {
    auto loaded = kin::load_profile(QFile::encodeName(parser.value(kProfileOption)).toStdString());
    if (!loaded) {
      std::cerr << "lapsurgie-console: " << loaded.error().message << "\n";
      return kProfileError;
    }
    launch.profile = std::move(loaded).value();
  } else {
    launch.profile = kin::shipped_profile();
  }
  return launch;
}

// One line on stdout so that a headless smoke run shows the model works.
std::string startup_line(const kin::InstrumentProfile& profile,
                         const lapsurgie::ui::InverseDisplay& sample) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(2);
  line << "lapsurgie-console: profile '" << profile.name << "' loaded; sample inverse: status "
       << kin::to_string(sample.status) << ", theta1 " << sample.theta1_deg << " deg, theta2 "
       << sample.theta2_deg << " deg, insertion " << sample.insertion_mm << " mm";
  if (!sample.message.isEmpty()) line << " (" << sample.message.toStdString() << ")";
  return line.str();
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication::setOrganizationName(QStringLiteral("lapsurgie"));
  QCoreApplication::setApplicationName(QStringLiteral("lapsurgie-console"));
  QCoreApplication::setApplicationVersion(
      QString::fromStdString(lapsurgie::core_build_info().project_version));
  QCommandLineParser parser;
  add_options(parser);

  // First parsed under a QCoreApplication, which needs no display, so that
  // --help, --version and a bad profile are answered headless. Qt's GUI
  // options (-platform …) fail this parse; QApplication strips them, and the
  // arguments are parsed again below. --help-all lists those options, so it
  // is left to the second parse as well.
  std::optional<Launch> launch;
  {
    const QCoreApplication probe(argc, argv);
    const QStringList arguments = QCoreApplication::arguments();
    const bool parsed = parser.parse(arguments);
    if (!parsed && !has_qt_gui_option(arguments)) return usage_error(parser);
    if (parsed && parser.isSet(kHeadlessOption) && !parser.isSet(QStringLiteral("help")) &&
        !parser.isSet(kVersionOption)) {
      return run_headless(parser);
    }
    if (parsed && !parser.isSet(QStringLiteral("help-all"))) {
      auto prepared = prepare(parser);
      if (const int* exit_code = std::get_if<int>(&prepared)) return *exit_code;
      launch = std::get<Launch>(std::move(prepared));
    }
  }

  lapsurgie::app::ConsoleApplication app(argc, argv);
  if (!launch) {
    if (!parser.parse(QCoreApplication::arguments())) return usage_error(parser);
    if (parser.isSet(QStringLiteral("help-all"))) parser.process(app);  // prints, exits 0
    auto prepared = prepare(parser);
    if (const int* exit_code = std::get_if<int>(&prepared)) return *exit_code;
    launch = std::get<Launch>(std::move(prepared));
  }

  {
    const lapsurgie::ui::InstrumentPanelController probe_instrument(launch->profile);
    std::cout << startup_line(probe_instrument.profile(), probe_instrument.result()) << std::endl;
  }
  lapsurgie::app::GuiOptions gui;
  if (!session_arguments(parser, gui.session)) return kUsageError;
  gui.open_hmd = parser.isSet(kHmdOption);
  if (parser.isSet(kScreenshotOption)) gui.screenshot_dir = parser.value(kScreenshotOption).toStdString();
  if (parser.isSet(kCalibrateOption)) {
    const std::string wizard = parser.value(kCalibrateOption).toStdString();
    if (wizard != "intrinsics" && wizard != "rcm" && wizard != "registration") {
      std::cerr << "lapsurgie-console: --calibrate: must be 'intrinsics', 'rcm' or 'registration' (got '" << wizard
                << "')\n";
      return kUsageError;
    }
    gui.calibrate = wizard;
  }
  gui.study_db = file_option(parser, kStudyDbOption);
  gui.review_dir = file_option(parser, kReviewOption);
  gui.quit_after_s = launch->quit_after_s;
  gui.profile = launch->profile;
  return lapsurgie::app::run_gui(gui);
}
