#include "lapsurgie/ui/review/review_timeline.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "lapsurgie/ui/events_panel.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::ui::review {

namespace rec = lapsurgie::recording;
using devices::recording::Recording;

namespace {

QString from_std(const std::string& text) { return QString::fromStdString(text); }

// For people (the list's column), not the journal's machine names.
QString kind_label(rec::JournalKind kind) {
  switch (kind) {
    case rec::JournalKind::session: return QObject::tr("session");
    case rec::JournalKind::config: return QObject::tr("config");
    case rec::JournalKind::calibration: return QObject::tr("calibration");
    case rec::JournalKind::event: return QObject::tr("event");
    case rec::JournalKind::fault: return QObject::tr("fault");
    case rec::JournalKind::operator_action: return QObject::tr("operator");
    case rec::JournalKind::recording: return QObject::tr("recording");
    case rec::JournalKind::video: return QObject::tr("video");
    case rec::JournalKind::task: return QObject::tr("task");
  }
  return QObject::tr("event");
}

QString entry_text(const std::string& arm, const std::string& name, const std::string& message) {
  QString text = arm.empty() ? from_std(name) : from_std(arm) + QLatin1Char(' ') + from_std(name);
  if (!message.empty()) text += QStringLiteral(": ") + from_std(message);
  return text;
}

/// The newest index whose time (by `time_of`) is ≤ wall_ns.
template <typename Range, typename TimeOf>
std::optional<std::size_t> newest_at(const Range& items, std::int64_t wall_ns, TimeOf time_of) {
  const auto after = std::upper_bound(items.begin(), items.end(), wall_ns,
                                      [&](std::int64_t t, const auto& item) { return t < time_of(item); });
  if (after == items.begin()) return std::nullopt;
  return static_cast<std::size_t>(std::distance(items.begin(), after) - 1);
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

lapsurgie::video::LatencySummary latency_summary(std::vector<double> samples) {
  lapsurgie::video::LatencySummary summary;
  if (samples.empty()) return summary;
  std::sort(samples.begin(), samples.end());
  const auto rank = [&](double share) {
    const auto index = static_cast<std::size_t>(std::ceil(share * static_cast<double>(samples.size()))) - 1;
    return samples[std::min(index, samples.size() - 1)];
  };
  summary.count = samples.size();
  summary.p50 = rank(0.50);
  summary.p99 = rank(0.99);
  summary.max = samples.back();
  return summary;
}

void append_number(std::string& out, double value, int decimals) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  out.append(buffer, result.ptr);
}

}  // namespace

std::vector<ReviewEvent> review_events(const Recording& recording) {
  std::vector<ReviewEvent> events;
  events.reserve(recording.journal.size() + recording.task_events.size());
  for (const rec::JournalEntry& entry : recording.journal) {
    events.push_back({entry.wall_ns, kind_label(entry.kind), entry_text(entry.arm, entry.name, entry.message),
                      entry.kind == rec::JournalKind::fault});
  }
  for (const auto& task : recording.task_events) {
    QString detail = from_std(task.detail);
    if (task.ring >= 0) detail += QObject::tr(" ring %1").arg(task.ring);
    if (task.peg >= 0) detail += QObject::tr(" peg %1").arg(task.peg);
    if (!task.error_type.empty()) detail += QStringLiteral(" (%1)").arg(from_std(task.error_type));
    events.push_back({task.wall_ns, QObject::tr("task event"),
                      entry_text(task.arm, task.kind, detail.trimmed().toStdString()), false});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const ReviewEvent& a, const ReviewEvent& b) { return a.wall_ns < b.wall_ns; });
  return events;
}

std::optional<std::size_t> cycle_index_at(const Recording& recording, std::int64_t wall_ns) {
  return newest_at(recording.cycles, wall_ns, [](const auto& cycle) { return cycle.wall_ns; });
}

std::optional<std::size_t> frame_index_at(const Recording& recording, std::int64_t wall_ns) {
  return newest_at(recording.video_frames, wall_ns, [](const auto& frame) { return frame.wall_ns; });
}

std::optional<std::size_t> event_index_at(const std::vector<ReviewEvent>& events, std::int64_t wall_ns) {
  return newest_at(events, wall_ns, [](const ReviewEvent& event) { return event.wall_ns; });
}

QStringList faults_at(const Recording& recording, std::size_t cycle) {
  const auto& at = recording.cycles.at(cycle);
  // The newest fault entry per arm and console-wide up to the cycle: what
  // the console's fault list held then (ActiveFaults words it).
  std::array<const rec::JournalEntry*, 3> newest{};
  for (const rec::JournalEntry& entry : recording.journal) {
    if (entry.wall_ns > at.wall_ns) break;
    if (entry.kind != rec::JournalKind::fault) continue;
    const auto arm = teleop::arm_from_string(entry.arm);
    newest[arm ? teleop::index_of(*arm) : 2] = &entry;
  }
  ActiveFaults faults;
  for (std::size_t i = 0; i < newest.size(); ++i) {
    if (!newest[i]) continue;
    teleop::Event event;
    if (i < 2) event.arm = teleop::kArms[i];
    event.name = newest[i]->name;
    event.message = newest[i]->message;
    event.latches = true;
    faults.on_event(event);
  }
  faults.on_states({at.record.arms[0].state, at.record.arms[1].state}, at.record.any_fault_latched);
  return faults.any() ? faults.text().split(QLatin1Char('\n')) : QStringList{};
}

video::HudVideo hud_video_at(const Recording& recording, std::int64_t wall_ns, std::optional<std::size_t> frame) {
  video::HudVideo hud;
  auto& summary = hud.summary;
  if (frame) {
    const auto& frames = recording.video_frames;
    const auto& shown = frames.at(*frame);
    summary.received = summary.presented = *frame + 1;
    summary.last_presented_age = std::max(0.0, seconds(wall_ns - shown.wall_ns));
    summary.frozen = summary.last_presented_age > kFrozenAfterS;
    std::vector<double> latencies;
    int last_second = 0;
    for (std::size_t j = *frame + 1; j-- > 0;) {
      const auto& f = frames[j];
      const std::int64_t age = wall_ns - f.wall_ns;
      if (age > 2'000'000'000) break;
      if (age <= 1'000'000'000) ++last_second;
      if (f.stamp_valid) latencies.push_back(seconds(f.wall_ns - f.stamp_capture_ns));
    }
    summary.fps = summary.frozen ? 0.0 : last_second;
    summary.recent_glass_to_glass = latency_summary(std::move(latencies));
    if (shown.stamp_valid && shown.eye_height > 0) {
      hud.stamp_strip_share =
          static_cast<double>(lapsurgie::video::timestamp_strip_height(shown.eye_width)) / shown.eye_height;
    }
  }
  if (summary.last_presented_age < 0.0 || summary.frozen) {
    const rec::JournalEntry* source = nullptr;
    for (const rec::JournalEntry& entry : recording.journal) {
      if (entry.wall_ns > wall_ns) break;
      if (entry.kind == rec::JournalKind::video) source = &entry;
    }
    if (source && (source->name == "stalled" || source->name == "lost")) hud.source_problem = from_std(source->message);
  }
  return hud;
}

bool unsecured_link(const Recording& recording) {
  for (const rec::JournalEntry& entry : recording.journal) {
    if (entry.kind != rec::JournalKind::session || entry.name != "session_start") continue;
    const auto arguments = entry.detail.find("arguments");
    if (arguments == entry.detail.end() || !arguments->is_array()) return false;
    return std::any_of(arguments->begin(), arguments->end(),
                       [](const nlohmann::json& argument) { return argument.is_string() && argument == "--insecure"; });
  }
  return false;
}

std::string review_csv_header() {
  std::string header = "t_s";
  for (const char* arm : {"left", "right"}) {
    for (const char* column :
         {"state", "theta1_deg", "theta2_deg", "insertion_mm", "jaw_deg", "ik_status", "published"}) {
      header += std::string(",") + arm + "_" + column;
    }
  }
  return header;
}

std::string review_csv(const Recording& recording, std::int64_t from_wall_ns, std::int64_t to_wall_ns) {
  std::string out = review_csv_header() + "\n";
  constexpr double kDeg = 180.0 / M_PI;
  for (const auto& cycle : recording.cycles) {
    if (cycle.wall_ns < from_wall_ns || cycle.wall_ns > to_wall_ns) continue;
    append_number(out, seconds(cycle.wall_ns - recording.start_wall_ns()), 6);
    for (const teleop::ArmTelemetry& arm : cycle.record.arms) {
      out += ',';
      out += teleop::to_string(arm.state);
      out += ',';
      if (arm.published) append_number(out, arm.theta1 * kDeg, 4);
      out += ',';
      if (arm.published) append_number(out, arm.theta2 * kDeg, 4);
      out += ',';
      if (arm.published) append_number(out, arm.insertion * 1000.0, 4);
      out += ',';
      append_number(out, arm.jaw * kDeg, 4);
      out += ',';
      if (arm.inverse_ran) out += kinematics::to_string(arm.inverse_status);
      out += arm.published ? ",1" : ",0";
    }
    out += '\n';
  }
  return out;
}

}  // namespace lapsurgie::ui::review
