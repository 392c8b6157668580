#include "lapsurgie/teleop/teleop_loop_thread.hpp"

#include <cmath>
#include <exception>
#include <future>
#include <limits>

#include "lapsurgie/teleop/realtime.hpp"

namespace lapsurgie::teleop {
namespace {

/// s: keyboard pedals not re-posted for this long count as released (a
/// stalled GUI thread must not keep a key pressed).
constexpr double kKeyboardPedalsHold = 0.200;
/// s: a recurring internal error is reported again at most this often.
constexpr double kInternalErrorReportInterval = 1.0;

}  // namespace

TeleopLoopThread::TeleopLoopThread(const TeleopConfig& config, LoopClock& clock, CommandSink sink,
                                   bool align_to_master)
    : clock_(clock),
      cycle_(config),
      sink_(std::move(sink)),
      loop_(clock, config.loop_rate),
      telemetry_(std::make_unique<Telemetry>()),
      frame_presented_at_(std::numeric_limits<double>::quiet_NaN()) {
  if (align_to_master) aligner_.emplace(loop_.period());
  // The console's loop: the surgeon sees the video (unless the configuration
  // says there is none or switches the hold off; the console then says so).
  if (config.video.enabled && config.video.hold_when_lost) cycle_.set_video_supervision(config.video.hold_after);
}

TeleopLoopThread::~TeleopLoopThread() { stop(); }

void TeleopLoopThread::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  memory_locked_ = lock_process_memory();
  // start() returns once the thread has asked for SCHED_FIFO, so realtime()
  // is settled for whoever reports it at start.
  std::promise<bool> scheduled;
  std::future<bool> scheduling = scheduled.get_future();
  thread_ = std::thread([this, scheduled = std::move(scheduled)]() mutable {
    scheduled.set_value(make_current_thread_realtime());
    loop_.run([this](const CycleTiming& timing) { run_cycle(timing); }, stop_);
  });
  realtime_ = scheduling.get();
}

void TeleopLoopThread::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void TeleopLoopThread::post_master_sample(Arm arm, const MasterSample& sample) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.samples[index_of(arm)].push(sample);
  const std::uint64_t index = ++master_posted_[index_of(arm)];
  if (master_observer_) master_observer_(arm, index, sample);
}

void TeleopLoopThread::set_master_sample_observer(MasterSampleObserver observer) {
  if (!thread_.joinable()) master_observer_ = std::move(observer);
}

void TeleopLoopThread::post_pedals(const Pedals& pedals) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.pedals = pedals;
}

void TeleopLoopThread::post_keyboard_pedals(const Pedals& pedals) {
  const double t = clock_.now();
  const std::lock_guard lock(inputs_mutex_);
  inputs_.keyboard_pedals = pedals;
  inputs_.keyboard_posted = t;
}

void TeleopLoopThread::set_keyboard_pedals_count(bool counts) {
  // Before start(): the loop thread reads it; afterwards a post would be needed.
  if (!thread_.joinable()) keyboard_pedals_count_ = counts;
}

void TeleopLoopThread::set_master_pedals_count(bool counts) {
  if (!thread_.joinable()) master_pedals_count_ = counts;
}

void TeleopLoopThread::post_robot_readiness(bool is_homed, bool is_busy) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.readiness = std::make_pair(is_homed, is_busy);
}

void TeleopLoopThread::post_frame_presented() {
  frame_presented_at_.store(clock_.now(), std::memory_order_relaxed);
}

void TeleopLoopThread::post_internal_error(const std::string& what) {
  const std::lock_guard lock(inputs_mutex_);
  if (!inputs_.internal_error) inputs_.internal_error = what;
}

void TeleopLoopThread::post_master_second_writer(std::optional<Arm> arm, const std::string& what) {
  const std::lock_guard lock(inputs_mutex_);
  for (Arm each : kArms) {
    if (arm && *arm != each) continue;
    auto& slot = inputs_.second_writer[index_of(each)];
    if (!slot) {
      slot = what;
      inputs_.second_writer_t[index_of(each)] = clock_.now();
    }
  }
}

void TeleopLoopThread::post_engage(Arm arm, bool engage) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.engage[index_of(arm)] = engage;
}

void TeleopLoopThread::post_acknowledge() {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.acknowledge = true;
}

void TeleopLoopThread::post_scale(double scale) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.scale = scale;
}

void TeleopLoopThread::post_absolute_orientation(bool requested) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.absolute_orientation = requested;
}

void TeleopLoopThread::post_measured_state(Arm arm, double t,
                                           const std::optional<Eigen::Isometry3d>& base_T_ee) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.measured[index_of(arm)] = t;
  if (base_T_ee) inputs_.measured_base_T_ee[index_of(arm)] = base_T_ee;
}

void TeleopLoopThread::post_robot_operating_state(RobotOperatingState state) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.robot = state;
}

void TeleopLoopThread::post_robot_link_lost(Arm arm) {
  const double t = clock_.now();
  const std::lock_guard lock(inputs_mutex_);
  inputs_.link_lost[index_of(arm)] = t;
}

void TeleopLoopThread::post_rcm_calibration(Arm arm, const RcmCalibration& calibration) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.rcm_calibration[index_of(arm)] = calibration;
}

void TeleopLoopThread::post_base_T_cam(const Eigen::Isometry3d& base_T_cam) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.base_T_cam = base_T_cam;
}

std::vector<Event> TeleopLoopThread::take_events() {
  const std::lock_guard lock(events_mutex_);
  std::vector<Event> taken;
  taken.assign(std::make_move_iterator(events_.begin()),
                           std::make_move_iterator(events_.end()));
  events_.clear();
  return taken;
}

void TeleopLoopThread::take_inputs(CycleInputs& record) {
  PendingInputs taken;
  std::array<std::uint64_t, 2> posted{};
  {
    std::unique_lock lock(inputs_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      // A poster holds it: take them next cycle. A poster that keeps it (an
      // ordinary thread preempted inside) is waited for on the second miss;
      // priority inheritance runs it at the loop's priority meanwhile, so
      // the wait is its few instructions, and samples never go stale here.
      if (++missed_takes_ < kMissedTakesBeforeWaiting) return;
      lock.lock();
    }
    missed_takes_ = 0;
    taken = std::move(inputs_);
    inputs_ = PendingInputs{};
    posted = master_posted_;
  }
  record.taken = true;
  if (taken.robot) {
    cycle_.set_robot_operating_state(*taken.robot);
    record.robot_state = static_cast<std::int8_t>(*taken.robot);
  }
  if (taken.readiness) {
    cycle_.set_robot_readiness(taken.readiness->first, taken.readiness->second);
    record.readiness = static_cast<std::int8_t>((taken.readiness->first ? 1 : 0) | (taken.readiness->second ? 2 : 0));
  }
  if (taken.internal_error) {
    record.internal_error = true;
    record.internal_error_t = clock_.now();
    latch_internal_error(*taken.internal_error, record.internal_error_t);
  }
  for (Arm arm : kArms) {
    const std::size_t i = index_of(arm);
    if (const auto& what = taken.second_writer[i]) {
      record.arms[i].second_writer = true;
      record.arms[i].second_writer_t = taken.second_writer_t[i].value_or(clock_.now());
      cycle_.report_master_second_writer(arm, *what, record.arms[i].second_writer_t);
    }
  }
  if (taken.keyboard_pedals) {
    keyboard_pedals_ = *taken.keyboard_pedals;
    keyboard_posted_ = taken.keyboard_posted;
  }
  // Calibration before engage requests of the same take: an engage never uses the old values.
  for (Arm arm : kArms) {
    if (taken.rcm_calibration[index_of(arm)]) {
      cycle_.set_rcm_calibration(arm, *taken.rcm_calibration[index_of(arm)]);
      record.arms[index_of(arm)].rcm_calibration = true;
    }
  }
  if (taken.base_T_cam) {
    cycle_.set_base_T_cam(*taken.base_T_cam);
    record.base_T_cam = true;
    store_pose(*taken.base_T_cam, record.base_T_cam_position, record.base_T_cam_quaternion_xyzw);
  }
  if (taken.pedals) master_pedals_ = *taken.pedals;
  if (taken.scale) {
    cycle_.set_scale(*taken.scale);
    record.scale_requested = true;
    record.scale = *taken.scale;
  }
  if (taken.absolute_orientation) {
    cycle_.set_absolute_orientation(*taken.absolute_orientation);
    record.absolute_orientation = *taken.absolute_orientation ? 1 : 0;
  }
  for (Arm arm : kArms) {
    const std::size_t i = index_of(arm);
    ArmCycleInputs& arm_record = record.arms[i];
    arm_record.master_posted = posted[i];
    if (taken.measured[i]) {
      cycle_.on_measured_state(arm, *taken.measured[i], taken.measured_base_T_ee[i]);
      arm_record.measured = true;
      arm_record.measured_t = *taken.measured[i];
      if (taken.measured_base_T_ee[i]) {
        arm_record.measured_has_pose = true;
        // The link posts validated (rigid) poses only, so the quaternion is exact.
        store_pose(*taken.measured_base_T_ee[i], arm_record.measured_position, arm_record.measured_quaternion_xyzw);
      }
    }
    if (taken.link_lost[i]) {
      cycle_.on_robot_link_lost(arm, *taken.link_lost[i]);
      arm_record.link_lost = true;
      arm_record.link_lost_t = *taken.link_lost[i];
    }
    for (std::size_t k = 0; k < taken.samples[i].size(); ++k) {
      const MasterSample& sample = taken.samples[i][k];
      cycle_.on_master_sample(arm, sample);
      if (!newest_arrival_ || sample.t > *newest_arrival_) newest_arrival_ = sample.t;
    }
    if (taken.engage[i]) {
      cycle_.request_engage(arm, *taken.engage[i]);
      arm_record.engage = *taken.engage[i] ? 1 : 0;
    }
  }
  if (taken.acknowledge) {
    cycle_.acknowledge();
    record.acknowledge = true;
  }
}

void TeleopLoopThread::apply_pedals(double t) {
  Pedals effective = master_pedals_count_ ? master_pedals_ : Pedals{};
  if (keyboard_pedals_count_ && keyboard_posted_ && t - *keyboard_posted_ <= kKeyboardPedalsHold) {
    effective.clutch = effective.clutch || keyboard_pedals_.clutch;
    effective.operator_present = effective.operator_present || keyboard_pedals_.operator_present;
    effective.camera = effective.camera || keyboard_pedals_.camera;
  }
  const bool changed = !applied_pedals_ || applied_pedals_->clutch != effective.clutch ||
                       applied_pedals_->operator_present != effective.operator_present ||
                       applied_pedals_->camera != effective.camera ||
                       applied_pedals_->clutch_taps != effective.clutch_taps;
  if (!changed) return;
  applied_pedals_ = effective;
  cycle_.set_pedals(effective);
}

void TeleopLoopThread::latch_internal_error(const std::string& what, double t) {
  ++internal_errors_;
  // Latched every time (nothing new is published); worded at most once a second.
  if (last_internal_error_event_ && t - *last_internal_error_event_ < kInternalErrorReportInterval) {
    cycle_.report_internal_error({}, t);
    return;
  }
  last_internal_error_event_ = t;
  cycle_.report_internal_error(what, t);
}

void TeleopLoopThread::hand_over_events(const std::vector<Event>& events) {
  unsent_events_.insert(unsent_events_.end(), events.begin(), events.end());
  if (unsent_events_.empty()) return;
  const std::unique_lock lock(events_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {
    // A reader holds it: hand them over next cycle; nobody taking them for
    // long must not grow memory without bound (the oldest go, counted).
    if (unsent_events_.size() > kMaxQueuedEvents) {
      const std::size_t excess = unsent_events_.size() - kMaxQueuedEvents;
      unsent_events_.erase(unsent_events_.begin(), unsent_events_.begin() + static_cast<std::ptrdiff_t>(excess));
      dropped_events_ += excess;
    }
    return;
  }
  for (Event& event : unsent_events_) events_.push_back(std::move(event));
  unsent_events_.clear();
  if (events_.size() > kMaxQueuedEvents) {
    const std::size_t excess = events_.size() - kMaxQueuedEvents;
    events_.erase(events_.begin(), events_.begin() + static_cast<std::ptrdiff_t>(excess));
    dropped_events_ += excess;
  }
}

void TeleopLoopThread::run_cycle(const CycleTiming& timing) {
  // The loop's exception boundary: whatever throws inside a cycle latches
  // internal_error and the cycle publishes nothing; the loop goes on (the
  // supervisor holds), it never reaches std::terminate.
  try {
    run_cycle_unguarded(timing);
  } catch (const std::exception& error) {
    latch_internal_error(std::string("teleoperation loop: ") + error.what(), timing.started);
  } catch (...) {
    latch_internal_error("teleoperation loop: an unknown exception", timing.started);
  }
}

void TeleopLoopThread::run_cycle_unguarded(const CycleTiming& timing) {
  newest_arrival_.reset();
  CycleInputs inputs;
  take_inputs(inputs);
  apply_pedals(timing.started);
  if (const double presented = frame_presented_at_.load(std::memory_order_relaxed);
      std::isfinite(presented) && presented != frame_presented_seen_) {
    frame_presented_seen_ = presented;
    cycle_.note_frame_presented(presented);
    inputs.frame_presented = true;
    inputs.frame_presented_t = presented;
  }
  if (aligner_ && newest_arrival_) loop_.shift_phase(aligner_->correction(timing.started, *newest_arrival_));
  CycleResult& result = result_;
  cycle_.step(timing.started, result);
  if (sink_) {
    try {
      sink_(result);
    } catch (...) {
      // Telemetry and events of this cycle still go out, then the fault.
      hand_over_events(result.events);
      throw;
    }
  }
  TelemetryRecord record = make_telemetry(result);
  record.cycle = timing.index;
  record.lateness = timing.lateness;
  record.compute = last_compute_;
  record.missed_deadlines = loop_.statistics().missed_deadlines;
  record.scale = cycle_.config().scale;
  record.pedals = cycle_.pedals();
  record.inputs = inputs;
  telemetry_->push(record);
  hand_over_events(result.events);
  last_compute_ = clock_.now() - timing.started;
}

}  // namespace lapsurgie::teleop
