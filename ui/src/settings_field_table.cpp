// The settings dialog's field table: the keys of resources/config/README.md,
// in the file's units, with the README's rules as hints (the parser decides).
#include <array>
#include <string_view>

#include "lapsurgie/video/sbs_layout.hpp"
#include "lapsurgie/video/video_config.hpp"

#include "settings_fields.hpp"

namespace lapsurgie::ui::detail {
namespace {

const QString kTeleoperation = QStringLiteral("Teleoperation");
const QString kLimits = QStringLiteral("Limits");
const QString kGrasper = QStringLiteral("Grasper");
const QString kArms = QStringLiteral("Arms");
const QString kDds = QStringLiteral("DDS");
const QString kVideo = QStringLiteral("Video");
const QString kConsole = QStringLiteral("Console");

// "limits.master_staleness_ms" → "/limits/master_staleness_ms".
std::string pointer_of(const QString& dotted_key) {
  return "/" + QString(dotted_key).replace(QLatin1Char('.'), QLatin1Char('/')).toStdString();
}

FieldSpec file_field(const QString& key, const QString& tab, const QString& label, const QString& unit,
                     const QString& rule, FieldKind kind = FieldKind::number, const QString& section = {}) {
  return FieldSpec{key, tab, section, label, unit, rule, kind, pointer_of(key), {}, {}, {}};
}

FieldSpec dds_field(const QString& key, const QString& label, const QString& rule, FieldKind kind,
                    const QString& fallback) {
  return FieldSpec{key, kDds, {}, label, {}, rule, kind, pointer_of(key), fallback, {}, {}};
}

void add_arm_fields(std::vector<FieldSpec>& specs, const QString& arm) {
  const QString section = arm == QLatin1String("left") ? QStringLiteral("Left arm") : QStringLiteral("Right arm");
  const QString prefix = QStringLiteral("arms.%1.").arg(arm);
  specs.push_back(file_field(prefix + QStringLiteral("profile"), kArms, QStringLiteral("Instrument profile"), {},
                             QStringLiteral("\"shipped\" or a profile file, relative to the configuration file"),
                             FieldKind::text, section));
  const std::array<QString, 3> axes{QStringLiteral("x"), QStringLiteral("y"), QStringLiteral("z")};
  for (std::size_t i = 0; i < axes.size(); ++i) {
    FieldSpec spec = file_field(prefix + QStringLiteral("rcm.") + axes[i], kArms,
                                QStringLiteral("Port (RCM) %1 in base").arg(axes[i]), QStringLiteral("m"),
                                QStringLiteral("finite; the neutral tip must stay reachable"), FieldKind::number,
                                section);
    spec.pointer = "/arms/" + arm.toStdString() + "/rcm/" + std::to_string(i);
    specs.push_back(spec);
  }
}

QString word_of(std::string_view word) {
  return QString::fromUtf8(word.data(), static_cast<qsizetype>(word.size()));
}

QString source_label(video::SourceKind kind) {
  switch (kind) {
    case video::SourceKind::test_pattern: return QStringLiteral("Test pattern");
    case video::SourceKind::v4l2_pair: return QStringLiteral("Two V4L2 cameras");
    case video::SourceKind::v4l2_side_by_side: return QStringLiteral("One V4L2 capture, both eyes side by side");
    case video::SourceKind::rtp_h264: return QStringLiteral("RTP/H.264 over UDP (patient side)");
    case video::SourceKind::simulator: return QStringLiteral("Simulator (lapsurgie-sim's stream)");
  }
  return word_of(video::to_string(kind));
}

// The optional "video" section. Its fallbacks are the loader's defaults, so
// an older file without the section shows what the console will use; as for
// dds.*, only a key the operator changes is written (the section is created
// then, holding just that key): untouched keys stay absent or keep their
// digits, and a later change of a default still reaches them.
void add_video_fields(std::vector<FieldSpec>& specs) {
  const video::VideoSourceConfig defaults;
  auto add = [&specs](const QString& key, const QString& section, const QString& label, const QString& unit,
                      const QString& rule, FieldKind kind, const QString& fallback) {
    specs.push_back(FieldSpec{key, kVideo, section, label, unit, rule, kind, pointer_of(key), fallback, {}, {}});
    return &specs.back();
  };
  const QString stream = QStringLiteral("Stream");
  add(QStringLiteral("video.enabled"), stream, QStringLiteral("Show video (open the source)"), {},
      QStringLiteral("false: no video, no source opened"), FieldKind::boolean,
      video::VideoConfig{}.enabled ? QStringLiteral("true") : QStringLiteral("false"));
  FieldSpec* source = add(QStringLiteral("video.source"), stream, QStringLiteral("Source"), {},
                          QStringLiteral("one of the five kinds"), FieldKind::choice, word_of(to_string(defaults.kind)));
  for (const auto kind : {video::SourceKind::simulator, video::SourceKind::rtp_h264, video::SourceKind::v4l2_pair,
                          video::SourceKind::v4l2_side_by_side, video::SourceKind::test_pattern}) {
    source->choices.push_back(Choice{word_of(to_string(kind)), source_label(kind)});
  }
  add(QStringLiteral("video.eye_width"), stream, QStringLiteral("Eye width"), QStringLiteral("px"),
      QStringLiteral("even, [64, 4096]"), FieldKind::integer, QString::number(defaults.eye_width));
  add(QStringLiteral("video.eye_height"), stream, QStringLiteral("Eye height"), QStringLiteral("px"),
      QStringLiteral("even, [64, 4096]"), FieldKind::integer, QString::number(defaults.eye_height));
  add(QStringLiteral("video.fps"), stream, QStringLiteral("Frame rate"), QStringLiteral("frames/s"),
      QStringLiteral("(0, 240]"), FieldKind::number, QString::number(defaults.fps));

  const QString network = QStringLiteral("Network (RTP/H.264, simulator)");
  add(QStringLiteral("video.address"), network, QStringLiteral("Receive on address"), {},
      QStringLiteral("non-empty: an address of this computer, or a multicast group"), FieldKind::text,
      QString::fromStdString(defaults.address));
  add(QStringLiteral("video.port"), network, QStringLiteral("UDP port"), {}, QStringLiteral("integer in [1, 65535]"),
      FieldKind::integer, QString::number(defaults.port));

  const QString cameras = QStringLiteral("Cameras (V4L2)");
  add(QStringLiteral("video.left_device"), cameras, QStringLiteral("Left camera (two cameras)"), {},
      QStringLiteral("non-empty; differs from the right camera"), FieldKind::text,
      QString::fromStdString(defaults.left_device));
  add(QStringLiteral("video.right_device"), cameras, QStringLiteral("Right camera (two cameras)"), {},
      QStringLiteral("non-empty; differs from the left camera"), FieldKind::text,
      QString::fromStdString(defaults.right_device));
  add(QStringLiteral("video.device"), cameras, QStringLiteral("Side-by-side capture device"), {},
      QStringLiteral("non-empty"), FieldKind::text, QString::fromStdString(defaults.device));

  const QString advanced = QStringLiteral("Pipeline and recovery");
  add(QStringLiteral("video.pipeline"), advanced, QStringLiteral("GStreamer pipeline"), {},
      QStringLiteral("empty = the source's default; else ends in 'appsink name=sink' or has appsinks "
                     "'left' and 'right'"),
      FieldKind::text, QString::fromStdString(defaults.pipeline));
  add(QStringLiteral("video.stall_timeout_ms"), advanced, QStringLiteral("Stalled after"), QStringLiteral("ms"),
      QStringLiteral("[10, 10000], longer than one frame"), FieldKind::number,
      QString::number(1e3 * defaults.stall_timeout));
  add(QStringLiteral("video.restart_interval_ms"), advanced, QStringLiteral("Restart a lost source every"),
      QStringLiteral("ms"), QStringLiteral("[100, 60000]"), FieldKind::number,
      QString::number(1e3 * defaults.restart_interval));
}

std::vector<FieldSpec> make_config_specs() {
  std::vector<FieldSpec> specs{
      file_field(QStringLiteral("loop_rate_hz"), kTeleoperation, QStringLiteral("Loop rate"), QStringLiteral("Hz"),
                 QStringLiteral("[100, 2000]")),
      file_field(QStringLiteral("scale"), kTeleoperation, QStringLiteral("Motion scale (tip / master)"), {},
                 QStringLiteral("[0.05, 1]")),
      file_field(QStringLiteral("absolute_orientation"), kTeleoperation, QStringLiteral("Absolute orientation"), {},
                 QStringLiteral("dVRK absolute-orientation mode"), FieldKind::boolean),

      file_field(QStringLiteral("limits.master_staleness_ms"), kLimits, QStringLiteral("Master staleness"),
                 QStringLiteral("ms"), QStringLiteral("(0, 200]")),
      file_field(QStringLiteral("limits.master_jump_mm"), kLimits, QStringLiteral("Master jump between samples"),
                 QStringLiteral("mm"), QStringLiteral("(0, 100]")),
      file_field(QStringLiteral("limits.tip_speed_m_s"), kLimits, QStringLiteral("Tip speed"), QStringLiteral("m/s"),
                 QStringLiteral("(0, 0.5]")),
      file_field(QStringLiteral("limits.tip_angular_speed_deg_s"), kLimits, QStringLiteral("Tip angular speed"),
                 QStringLiteral("deg/s"), QStringLiteral("(0, 720]")),
      file_field(QStringLiteral("limits.robot_link_deadline_ms"), kLimits, QStringLiteral("Robot link deadline"),
                 QStringLiteral("ms"), QStringLiteral("(0, 500]")),
      file_field(QStringLiteral("limits.absolute_orientation_gate_deg"), kLimits,
                 QStringLiteral("Absolute orientation gate"), QStringLiteral("deg"), QStringLiteral("(0, 30]")),
      file_field(QStringLiteral("limits.gripper_min_deg"), kLimits, QStringLiteral("Lowest valid gripper reading"),
                 QStringLiteral("deg"), QStringLiteral("[-180, 180)")),
      file_field(QStringLiteral("limits.gripper_max_deg"), kLimits, QStringLiteral("Highest valid gripper reading"),
                 QStringLiteral("deg"), QStringLiteral("(gripper_min_deg, 180]")),

      file_field(QStringLiteral("grasper.g_zero_deg"), kGrasper, QStringLiteral("Gripper angle for a closed jaw"),
                 QStringLiteral("deg"), QStringLiteral("[limits.gripper_min_deg, limits.gripper_max_deg)")),
      file_field(QStringLiteral("grasper.g_max_deg"), kGrasper, QStringLiteral("Gripper angle for an open jaw"),
                 QStringLiteral("deg"), QStringLiteral("(g_zero_deg, limits.gripper_max_deg]")),
      file_field(QStringLiteral("grasper.jaw_rate_deg_s"), kGrasper, QStringLiteral("Jaw rate"),
                 QStringLiteral("deg/s"), QStringLiteral("(0, 3600]")),
      file_field(QStringLiteral("grasper.jaw_rate_slow_deg_s"), kGrasper, QStringLiteral("Slow jaw rate"),
                 QStringLiteral("deg/s"), QStringLiteral("(0, jaw_rate_deg_s]")),
      file_field(QStringLiteral("grasper.slow_period_s"), kGrasper,
                 QStringLiteral("Slow period after engage / release"), QStringLiteral("s"), QStringLiteral("[0, 5]")),
  };
  add_arm_fields(specs, QStringLiteral("left"));
  add_arm_fields(specs, QStringLiteral("right"));

  const QString ros_namespace = QStringLiteral("ROS namespace: '/'-separated letters, digits, '_'");
  const QString ros_token = QStringLiteral("ROS name token: letters, digits, '_'; left and right differ");
  specs.push_back(dds_field(QStringLiteral("dds.domain_id"), QStringLiteral("Domain id"),
                            QStringLiteral("integer in [0, 232]"), FieldKind::integer, QStringLiteral("0")));
  specs.push_back(dds_field(QStringLiteral("dds.topic_prefix"), QStringLiteral("Humanoid topic prefix"),
                            ros_namespace, FieldKind::text, QStringLiteral("/lapsurgie")));
  specs.push_back(dds_field(QStringLiteral("dds.arm_names.left"), QStringLiteral("Left arm name"), ros_token,
                            FieldKind::text, QStringLiteral("left")));
  specs.push_back(dds_field(QStringLiteral("dds.arm_names.right"), QStringLiteral("Right arm name"), ros_token,
                            FieldKind::text, QStringLiteral("right")));
  specs.push_back(dds_field(QStringLiteral("dds.master_names.left"), QStringLiteral("Left master (dVRK)"), ros_token,
                            FieldKind::text, QStringLiteral("MTML")));
  specs.push_back(dds_field(QStringLiteral("dds.master_names.right"), QStringLiteral("Right master (dVRK)"),
                            ros_token, FieldKind::text, QStringLiteral("MTMR")));
  specs.push_back(dds_field(QStringLiteral("dds.console_namespace"), QStringLiteral("Pedal namespace (dVRK)"),
                            ros_namespace, FieldKind::text, QStringLiteral("/console")));
  add_video_fields(specs);
  return specs;
}

FieldSpec preference(const QString& key, const QString& label, const QString& unit, const QString& rule,
                     FieldKind kind, const QString& section = {}) {
  return FieldSpec{key, kConsole, section, label, unit, rule, kind, {}, {}, {}, {}};
}

std::vector<FieldSpec> make_preference_specs() {
  std::vector<FieldSpec> specs{
      preference(QStringLiteral("preferences.warning_band_deg"), QStringLiteral("Warning band |θ|"),
                 QStringLiteral("deg"), QStringLiteral("1–89"), FieldKind::number),
      preference(QStringLiteral("preferences.clutch_key"), QStringLiteral("Clutch pedal key"), {},
                 QStringLiteral("one key, no modifiers, not shared"), FieldKind::key),
      preference(QStringLiteral("preferences.operator_present_key"), QStringLiteral("Operator-present pedal key"), {},
                 QStringLiteral("one key, no modifiers, not shared"), FieldKind::key),
      preference(QStringLiteral("preferences.camera_key"), QStringLiteral("Camera pedal key"), {},
                 QStringLiteral("one key, no modifiers, not shared"), FieldKind::key),
  };
  // The station's head-mounted display: applied at once, like the warning band.
  const QString hmd = QStringLiteral("Head-mounted display");
  specs.push_back(preference(QStringLiteral("preferences.hmd_screen"), QStringLiteral("Screen"), {},
                             QStringLiteral("a screen by name; the primary screen when empty"), FieldKind::screen,
                             hmd));
  FieldSpec mode = preference(QStringLiteral("preferences.hmd_sbs_mode"), QStringLiteral("Side-by-side mode"), {},
                              QStringLiteral("as the display takes it"), FieldKind::choice, hmd);
  mode.choices = {Choice{word_of(to_string(video::SbsMode::full)), QStringLiteral("Full side-by-side")},
                  Choice{word_of(to_string(video::SbsMode::half)), QStringLiteral("Half side-by-side")}};
  mode.explanation = QStringLiteral("Full: both eyes at full width (3840×1080). Half: both squeezed into one "
                                    "1920×1080 frame, which the display stretches back.");
  specs.push_back(mode);
  specs.push_back(preference(QStringLiteral("preferences.hud_disparity_px"), QStringLiteral("HUD disparity"),
                             QStringLiteral("px"), QStringLiteral("0–200; 0 puts the HUD at the screen's depth"),
                             FieldKind::integer, hmd));
  return specs;
}

}  // namespace

const std::vector<FieldSpec>& config_field_specs() {
  static const std::vector<FieldSpec> specs = make_config_specs();
  return specs;
}

const std::vector<FieldSpec>& preference_field_specs() {
  static const std::vector<FieldSpec> specs = make_preference_specs();
  return specs;
}

const std::vector<ReadOnlySpec>& read_only_specs() {
  static const std::vector<ReadOnlySpec> specs{
      {kTeleoperation, QStringLiteral("From calibration / the file (not edited here)"),
       QStringLiteral("base_T_cam (p m, q xyzw)"), "/base_T_cam"},
      {kTeleoperation, QStringLiteral("From calibration / the file (not edited here)"),
       QStringLiteral("view_R_master (q xyzw)"), "/view_R_master"},
      {kArms, QStringLiteral("Left arm"), QStringLiteral("Neutral tip (p m, q xyzw; from the file)"),
       "/arms/left/neutral_tip"},
      {kArms, QStringLiteral("Right arm"), QStringLiteral("Neutral tip (p m, q xyzw; from the file)"),
       "/arms/right/neutral_tip"},
  };
  return specs;
}

const std::vector<QString>& tab_titles() {
  static const std::vector<QString> titles{kTeleoperation, kLimits, kGrasper, kArms, kDds, kVideo, kConsole};
  return titles;
}

}  // namespace lapsurgie::ui::detail
