#pragma once
// The demo's patient side as child processes of the console: lapsurgie-sim
// (and, with --robot g1, lapsurgie-g1-bridge) on the demo's DDS domains, on
// this machine only. Started before the session, stopped (SIGTERM — the
// simulator publishes DISABLED, the bridge releases the arms over its ramp —
// then SIGKILL after a grace period) when the console exits, and by the
// kernel (PR_SET_PDEATHSIG) if the console dies, so a demo never leaves a
// patient side behind. Plain POSIX: the headless and the GUI console both use
// it; start() from the thread that lives as long as the process (the main
// thread: the death signal follows the thread).

#include <sys/types.h>

#include <optional>
#include <string>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::app {

class ChildProgram {
 public:
  /// `name` ("lapsurgie-sim"), its directory in the build tree relative to
  /// app/console ("../sim"), and how long it may take to stop after SIGTERM.
  ChildProgram(std::string name, std::string build_directory, double stop_grace_s = 3.0);
  ~ChildProgram();
  ChildProgram(const ChildProgram&) = delete;
  ChildProgram& operator=(const ChildProgram&) = delete;

  /// The program next to this executable (installed, AppImage) or in the
  /// build tree, else on PATH; empty when not found.
  [[nodiscard]] std::string find_executable() const;

  /// Starts the program with `arguments`.
  Expected<bool> start(const std::vector<std::string>& arguments);
  void stop();
  /// None while it runs; otherwise how it ended (once it was started).
  [[nodiscard]] std::optional<std::string> ended();
  [[nodiscard]] std::string describe() const;

 private:
  std::string name_;
  std::string build_directory_;
  double stop_grace_s_;
  pid_t pid_ = -1;
  std::string command_;
  std::optional<std::string> ended_;
};

}  // namespace lapsurgie::app
