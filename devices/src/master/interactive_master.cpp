#include "lapsurgie/devices/interactive_master.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <sstream>
#include <thread>
#include <utility>

#include "lapsurgie/devices/dds/messages.hpp"
#include "stream_thread.hpp"

namespace lapsurgie::devices {

using teleop::Arm;

InteractiveHands::InteractiveHands(const std::array<Eigen::Isometry3d, 2>& master_T_m) : master_T_m_(master_T_m) {}

void InteractiveHands::set_pose(Arm arm, const Eigen::Isometry3d& master_T_m) {
  const std::lock_guard lock(mutex_);
  master_T_m_[teleop::index_of(arm)] = master_T_m;
}

void InteractiveHands::set_gripper(Arm arm, double gripper) {
  const std::lock_guard lock(mutex_);
  gripper_[teleop::index_of(arm)] = gripper;
}

Eigen::Isometry3d InteractiveHands::pose(Arm arm) const {
  const std::lock_guard lock(mutex_);
  return master_T_m_[teleop::index_of(arm)];
}

double InteractiveHands::gripper(Arm arm) const {
  const std::lock_guard lock(mutex_);
  return gripper_[teleop::index_of(arm)];
}

namespace {

using Clock = detail::StreamThread::Clock;

class InteractiveMaster final : public MasterInput {
 public:
  InteractiveMaster(std::shared_ptr<const InteractiveHands> hands, InteractiveMasterOptions options)
      : hands_(std::move(hands)), options_(options) {}
  ~InteractiveMaster() override { stop(); }

  Expected<bool> start(MasterSink sink) override {
    if (thread_.started()) return Error{"interactive master already started"};
    sink_ = std::move(sink);
    thread_.start([this] { stream(); });
    return true;
  }

  void stop() override { thread_.stop(); }

  [[nodiscard]] std::string describe() const override {
    std::ostringstream text;
    text << "interactive master (mouse and keyboard), " << options_.stream_rate_hz << " Hz";
    return text.str();
  }

 private:
  void send_current_hands() {
    for (Arm arm : teleop::kArms) {
      teleop::MasterSample sample;
      sample.master_T_m = hands_->pose(arm);
      sample.gripper = hands_->gripper(arm);
      sample.stamp_ns = dds::wall_clock_now_ns();
      if (sink_.sample) sink_.sample(arm, sample);
    }
  }

  void stream() {
    const auto period = detail::StreamThread::period_of(options_.stream_rate_hz);
    Clock::time_point next = Clock::now();
    while (thread_.wait_until(next)) {
      send_current_hands();
      next += period;
      // After a stall (a suspended process), resume the rhythm, no burst.
      if (next < Clock::now()) next = Clock::now() + period;
    }
  }

  std::shared_ptr<const InteractiveHands> hands_;
  InteractiveMasterOptions options_;
  MasterSink sink_;
  detail::StreamThread thread_;  ///< last: stopped (joined) before the members it uses go
};

}  // namespace

Expected<std::unique_ptr<MasterInput>> make_interactive_master(std::shared_ptr<const InteractiveHands> hands,
                                                                InteractiveMasterOptions options) {
  if (!hands) return Error{"interactive master: no hands to stream (null pointer)"};
  if (!(std::isfinite(options.stream_rate_hz) && options.stream_rate_hz >= 10.0 &&
        options.stream_rate_hz <= 10000.0)) {
    std::ostringstream text;
    text << "interactive master: stream rate must be 10–10000 Hz, not " << options.stream_rate_hz;
    return Error{text.str()};
  }
  return std::unique_ptr<MasterInput>(std::make_unique<InteractiveMaster>(std::move(hands), options));
}

}  // namespace lapsurgie::devices
