#include "simulator_process.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>
#include <vector>

extern char** environ;

namespace lapsurgie::app {
namespace {

namespace fs = std::filesystem;

constexpr auto kStopGrace = std::chrono::seconds(3);

bool executable(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
}

std::string how_it_ended(int status) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return "lapsurgie-sim could not be executed";
  if (WIFEXITED(status)) return "lapsurgie-sim exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "lapsurgie-sim was killed by signal " + std::to_string(WTERMSIG(status));
  return "lapsurgie-sim ended";
}

}  // namespace

SimulatorProcess::~SimulatorProcess() { stop(); }

std::string SimulatorProcess::find_executable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    for (const fs::path& candidate : {self.parent_path() / "lapsurgie-sim", self.parent_path() / "../sim/lapsurgie-sim"}) {
      if (executable(candidate)) return fs::weakly_canonical(candidate).string();
    }
  }
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (std::size_t begin = 0; begin <= dirs.size();) {
      const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / "lapsurgie-sim";
      if (end > begin && executable(candidate)) return candidate.string();
      begin = end + 1;
    }
  }
  return {};
}

Expected<bool> SimulatorProcess::start(int domain_id, const std::vector<std::string>& extra_arguments) {
  if (pid_ > 0) return Error{"lapsurgie-sim already started"};
  const std::string program = find_executable();
  if (program.empty()) return Error{"lapsurgie-sim not found next to lapsurgie-console nor on PATH"};
  const std::string domain = std::to_string(domain_id);
  std::vector<std::string> words{program, "--domain", domain, "--loopback-only", "--quiet"};
  words.insert(words.end(), extra_arguments.begin(), extra_arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) return Error{"cannot start " + program + ": " + std::strerror(errno)};
  if (child == 0) {
    // Only async-signal-safe calls between fork and exec. If the console
    // dies without stopping it (a crash, SIGKILL), the kernel sends the
    // simulator SIGTERM: a demo never leaves a patient side running.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(126);  // the console died before prctl
    ::execve(program.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  pid_ = child;
  command_ = program;
  for (std::size_t i = 1; i < words.size(); ++i) command_ += " " + words[i];
  ended_.reset();
  return true;
}

std::optional<std::string> SimulatorProcess::ended() {
  if (pid_ > 0) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      ended_ = how_it_ended(status);
      pid_ = -1;
    }
  }
  return ended_;
}

void SimulatorProcess::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + kStopGrace;
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ended_ = "stopped";
  pid_ = -1;
}

std::string SimulatorProcess::describe() const {
  return pid_ > 0 ? "lapsurgie-sim (pid " + std::to_string(pid_) + "): " + command_ : "lapsurgie-sim not running";
}

}  // namespace lapsurgie::app
