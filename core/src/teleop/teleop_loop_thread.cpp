#include "lapsurgie/teleop/teleop_loop_thread.hpp"

#include <future>

#include "lapsurgie/teleop/realtime.hpp"

namespace lapsurgie::teleop {

TeleopLoopThread::TeleopLoopThread(const TeleopConfig& config, LoopClock& clock, CommandSink sink,
                                   bool align_to_master)
    : clock_(clock),
      cycle_(config),
      sink_(std::move(sink)),
      loop_(clock, config.loop_rate),
      telemetry_(std::make_unique<Telemetry>()) {
  if (align_to_master) aligner_.emplace(loop_.period());
}

TeleopLoopThread::~TeleopLoopThread() { stop(); }

void TeleopLoopThread::start() {
  if (thread_.joinable()) return;
  stop_ = false;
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
}

void TeleopLoopThread::post_pedals(const Pedals& pedals) {
  const std::lock_guard lock(inputs_mutex_);
  inputs_.pedals = pedals;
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
  std::vector<Event> taken(std::make_move_iterator(events_.begin()),
                           std::make_move_iterator(events_.end()));
  events_.clear();
  return taken;
}

void TeleopLoopThread::take_inputs() {
  PendingInputs taken;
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
  }
  if (taken.robot) cycle_.set_robot_operating_state(*taken.robot);
  // Calibration before engage requests of the same take: an engage never uses the old values.
  for (Arm arm : kArms) {
    if (taken.rcm_calibration[index_of(arm)]) {
      cycle_.set_rcm_calibration(arm, *taken.rcm_calibration[index_of(arm)]);
    }
  }
  if (taken.base_T_cam) cycle_.set_base_T_cam(*taken.base_T_cam);
  if (taken.pedals) cycle_.set_pedals(*taken.pedals);
  if (taken.scale) cycle_.set_scale(*taken.scale);
  if (taken.absolute_orientation) cycle_.set_absolute_orientation(*taken.absolute_orientation);
  for (Arm arm : kArms) {
    const std::size_t i = index_of(arm);
    if (taken.measured[i]) {
      cycle_.on_measured_state(arm, *taken.measured[i], taken.measured_base_T_ee[i]);
    }
    if (taken.link_lost[i]) cycle_.on_robot_link_lost(arm, *taken.link_lost[i]);
    for (std::size_t k = 0; k < taken.samples[i].size(); ++k) {
      const MasterSample& sample = taken.samples[i][k];
      cycle_.on_master_sample(arm, sample);
      if (!newest_arrival_ || sample.t > *newest_arrival_) newest_arrival_ = sample.t;
    }
    if (taken.engage[i]) cycle_.request_engage(arm, *taken.engage[i]);
  }
  if (taken.acknowledge) cycle_.acknowledge();
}

void TeleopLoopThread::hand_over_events(std::vector<Event>&& events) {
  for (Event& event : events) unsent_events_.push_back(std::move(event));
  if (unsent_events_.empty()) return;
  const std::unique_lock lock(events_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // a reader holds it: hand them over next cycle
  for (Event& event : unsent_events_) events_.push_back(std::move(event));
  unsent_events_.clear();
}

void TeleopLoopThread::run_cycle(const CycleTiming& timing) {
  newest_arrival_.reset();
  take_inputs();
  if (aligner_ && newest_arrival_) loop_.shift_phase(aligner_->correction(timing.started, *newest_arrival_));
  CycleResult result = cycle_.step(timing.started);
  if (sink_) sink_(result);
  TelemetryRecord record = make_telemetry(result);
  record.cycle = timing.index;
  record.lateness = timing.lateness;
  record.compute = last_compute_;
  record.missed_deadlines = loop_.statistics().missed_deadlines;
  record.scale = cycle_.config().scale;
  record.pedals = cycle_.pedals();
  telemetry_->push(record);
  hand_over_events(std::move(result.events));
  last_compute_ = clock_.now() - timing.started;
}

}  // namespace lapsurgie::teleop
