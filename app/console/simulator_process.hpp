#pragma once
// The demo's patient side: lapsurgie-sim as a child process on the demo's
// DDS domain, on this machine only. Started before the session, stopped
// (SIGTERM — it publishes DISABLED — then SIGKILL after a grace period)
// when the console exits, and by the kernel (PR_SET_PDEATHSIG) if the console
// dies, so a demo never leaves a simulator behind. Plain POSIX: the headless
// and the GUI console both use it; start() from the thread that lives as
// long as the process (the main thread: the death signal follows the thread).

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::app {

class SimulatorProcess {
 public:
  SimulatorProcess() = default;
  ~SimulatorProcess();
  SimulatorProcess(const SimulatorProcess&) = delete;
  SimulatorProcess& operator=(const SimulatorProcess&) = delete;

  /// lapsurgie-sim next to this executable (installed, AppImage) or in the
  /// build tree's app/sim, else on PATH; empty when not found.
  static std::string find_executable();

  /// Starts `lapsurgie-sim --domain D --loopback-only --quiet` plus
  /// `extra_arguments` (the demo's video stream: --video-port P).
  Expected<bool> start(int domain_id, const std::vector<std::string>& extra_arguments = {});
  void stop();
  /// None while it runs; otherwise how it ended (once it was started).
  [[nodiscard]] std::optional<std::string> ended();
  [[nodiscard]] std::string describe() const;

 private:
  pid_t pid_ = -1;
  std::string command_;
  std::optional<std::string> ended_;
};

}  // namespace lapsurgie::app
