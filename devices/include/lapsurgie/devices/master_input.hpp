#pragma once
// A source of master input for the teleoperation loop: the dVRK over DDS, a
// scripted master file, later the GUI's simulated master. It delivers raw
// samples (not validated: the supervisor does that) and pedal changes to a
// sink; the sink stamps them with the loop clock.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices {

struct MasterSink {
  /// A master sample; `sample.t` is left 0 (the sink stamps it with the
  /// loop clock), `sample.stamp` is the source's time (system clock, s).
  std::function<void(teleop::Arm, const teleop::MasterSample& sample)> sample;
  /// The whole pedal state, on every change.
  std::function<void(const teleop::Pedals&)> pedals;
  /// Operator requests a script may carry (a dVRK master sends none).
  std::function<void(teleop::Arm, bool engage)> engage;
  std::function<void()> acknowledge;
  /// A console-wide request: true = engage both arms, false = disengage
  /// both (the dVRK master: each valid /console/teleop/enable message).
  std::function<void(bool enable)> teleop_enable;
  /// A second writer on a master topic of `arm` (nullopt: a pedal or
  /// teleop/enable, both arms), once per such writer; its samples are
  /// dropped by the input (docs/security.md "One commanding console").
  std::function<void(std::optional<teleop::Arm> arm, const std::string& what)> second_writer;
  /// The loop clock (s). A source whose parts arrive apart (the dVRK's
  /// gripper on its own topic) stamps them with it (MasterSample::gripper_t).
  /// Unset: CLOCK_MONOTONIC in seconds, which is teleop::MonotonicClock.
  std::function<double()> now;
};

class MasterInput {
 public:
  virtual ~MasterInput() = default;
  /// Begins delivering to the sink (from the input's own thread or DDS thread).
  virtual Expected<bool> start(MasterSink sink) = 0;
  /// Stops delivering; no sink call happens after it returns.
  virtual void stop() = 0;
  /// For people: "dVRK over DDS domain 0 (MTML, MTMR)", "script FILE".
  [[nodiscard]] virtual std::string describe() const = 0;
  /// True once a script has played to its end (a live master never ends).
  [[nodiscard]] virtual bool finished() const { return false; }
  /// Messages refused at the edge since creation (malformed, out of range).
  [[nodiscard]] virtual std::uint64_t rejected() const { return 0; }
};

}  // namespace lapsurgie::devices
