#include "lapsurgie/devices/scripted_master.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "lapsurgie/devices/dds/messages.hpp"
#include "stream_thread.hpp"
#include "lapsurgie/io/text_file.hpp"

namespace lapsurgie::devices {
namespace {

using teleop::Arm;
using teleop::MasterScriptLine;
using Clock = detail::StreamThread::Clock;

class ScriptedMaster final : public MasterInput {
 public:
  ScriptedMaster(std::string name, std::vector<MasterScriptLine> lines, ScriptedMasterOptions options)
      : name_(std::move(name)), lines_(std::move(lines)), options_(options) {}
  ~ScriptedMaster() override { stop(); }

  Expected<bool> start(MasterSink sink) override {
    if (thread_.started()) return Error{"scripted master '" + name_ + "' already started"};
    sink_ = std::move(sink);
    thread_.start([this] { play(); });
    return true;
  }

  void stop() override { thread_.stop(); }

  [[nodiscard]] std::string describe() const override {
    std::ostringstream text;
    text << "script " << name_ << " (" << lines_.size() << " lines, "
         << (lines_.empty() ? 0.0 : lines_.back().t - lines_.front().t) << " s"
         << (options_.repeat_period ? ", repeating" : "") << ")";
    return text.str();
  }
  [[nodiscard]] bool finished() const override { return finished_; }

 private:
  struct ArmState {
    std::optional<Eigen::Isometry3d> master_T_m;
    double gripper = 0.0;
  };

  void send_sample(Arm arm, const Eigen::Isometry3d& master_T_m) {
    teleop::MasterSample sample;
    sample.master_T_m = master_T_m;
    sample.gripper = arms_[teleop::index_of(arm)].gripper;
    sample.stamp_ns = dds::wall_clock_now_ns();
    if (sink_.sample) sink_.sample(arm, sample);
  }

  void apply(const MasterScriptLine& line) {
    const bool pedal_change = line.clutch || line.operator_present || line.camera;
    if (line.clutch) pedals_.clutch = *line.clutch;
    if (line.operator_present) pedals_.operator_present = *line.operator_present;
    if (line.camera) pedals_.camera = *line.camera;
    if (pedal_change && sink_.pedals) sink_.pedals(pedals_);
    if (line.acknowledge && *line.acknowledge && sink_.acknowledge) sink_.acknowledge();
    if (!line.arm) return;
    ArmState& arm = arms_[teleop::index_of(*line.arm)];
    if (line.gripper) arm.gripper = *line.gripper;
    if (line.pose) {
      // A pose that is not usable is sent once, as written, for the
      // supervisor to reject; the stream goes on from the last good one.
      if (line.pose->matrix().allFinite()) arm.master_T_m = *line.pose;
      send_sample(*line.arm, *line.pose);
    } else if (line.gripper && arm.master_T_m) {
      send_sample(*line.arm, *arm.master_T_m);
    }
    if (line.engage && sink_.engage) sink_.engage(*line.arm, *line.engage);
  }

  void stream_current_poses() {
    for (Arm arm : teleop::kArms) {
      const auto& pose = arms_[teleop::index_of(arm)].master_T_m;
      if (pose) send_sample(arm, *pose);
    }
  }

  void play() {
    const auto period = detail::StreamThread::period_of(options_.stream_rate_hz);
    Clock::time_point start = Clock::now();
    const double t0 = lines_.empty() ? 0.0 : lines_.front().t;
    auto due_of = [&](double t) {
      return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t - t0));
    };
    Clock::time_point next_stream = start;
    std::size_t next_line = 0;
    while (true) {
      const bool lines_left = next_line < lines_.size();
      const Clock::time_point line_due = lines_left ? due_of(lines_[next_line].t) : Clock::time_point::max();
      if (line_due <= next_stream) {
        if (!thread_.wait_until(line_due)) return;
        // Lines due at the same time are applied together, in file order.
        const double t = lines_[next_line].t;
        while (next_line < lines_.size() && lines_[next_line].t == t) apply(lines_[next_line++]);
        if (next_line == lines_.size()) {
          if (options_.repeat_period) {
            start += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*options_.repeat_period));
            next_line = 0;
          } else {
            finished_ = true;
          }
        }
        next_stream = Clock::now() + period;
      } else {
        if (!thread_.wait_until(next_stream)) return;
        stream_current_poses();
        next_stream += period;
        // After a stall (a suspended process), resume the rhythm, no burst.
        if (next_stream < Clock::now()) next_stream = Clock::now() + period;
      }
    }
  }

  std::string name_;
  std::vector<MasterScriptLine> lines_;
  ScriptedMasterOptions options_;
  MasterSink sink_;
  std::array<ArmState, 2> arms_{};
  teleop::Pedals pedals_;
  std::atomic<bool> finished_{false};
  detail::StreamThread thread_;  ///< last: stopped (joined) before the members it uses go
};

}  // namespace

Expected<std::unique_ptr<MasterInput>> make_scripted_master_from_lines(
    const std::string& name, const std::vector<std::string>& lines, ScriptedMasterOptions options) {
  if (!(std::isfinite(options.stream_rate_hz) && options.stream_rate_hz >= 10.0 &&
        options.stream_rate_hz <= 10000.0)) {
    return Error{"scripted master: stream rate must be 10–10000 Hz"};
  }
  std::vector<MasterScriptLine> parsed;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    auto line = teleop::parse_master_script_line(lines[i]);
    const std::string where = name + ": line " + std::to_string(i + 1) + ": ";
    if (!line) return Error{where + line.error().message};
    if (!parsed.empty() && line->t < parsed.back().t) {
      return Error{where + "key 't': earlier than the line before (lines must be in time order)"};
    }
    parsed.push_back(std::move(line).value());
  }
  if (parsed.empty()) return Error{name + ": no master lines"};
  if (options.repeat_period &&
      !(std::isfinite(*options.repeat_period) && *options.repeat_period > 0.0 &&
        *options.repeat_period >= parsed.back().t - parsed.front().t)) {
    return Error{name + ": repeat period must be at least the script's duration (" +
                 std::to_string(parsed.back().t - parsed.front().t) + " s)"};
  }
  return std::unique_ptr<MasterInput>(std::make_unique<ScriptedMaster>(name, std::move(parsed), options));
}

Expected<std::unique_ptr<MasterInput>> make_scripted_master(const std::string& path,
                                                             ScriptedMasterOptions options) {
  auto text = io::read_text_file(path);
  if (!text) return text.error();
  std::vector<std::string> lines;
  std::istringstream stream(text.value());
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return make_scripted_master_from_lines(path, lines, options);
}

}  // namespace lapsurgie::devices
