#include "child_program.hpp"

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

bool executable(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
}

std::string how_it_ended(const std::string& name, int status) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return name + " could not be executed";
  if (WIFEXITED(status)) return name + " exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return name + " was killed by signal " + std::to_string(WTERMSIG(status));
  return name + " ended";
}

}  // namespace

ChildProgram::ChildProgram(std::string name, std::string build_directory, double stop_grace_s)
    : name_(std::move(name)), build_directory_(std::move(build_directory)), stop_grace_s_(stop_grace_s) {}

ChildProgram::~ChildProgram() { stop(); }

std::string ChildProgram::find_executable() const {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    for (const fs::path& candidate : {self.parent_path() / name_, self.parent_path() / build_directory_ / name_}) {
      if (executable(candidate)) return fs::weakly_canonical(candidate).string();
    }
  }
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    for (std::size_t begin = 0; begin <= dirs.size();) {
      const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / name_;
      if (end > begin && executable(candidate)) return candidate.string();
      begin = end + 1;
    }
  }
  return {};
}

Expected<bool> ChildProgram::start(const std::vector<std::string>& arguments) {
  if (pid_ > 0) return Error{name_ + " already started"};
  const std::string program = find_executable();
  if (program.empty()) return Error{name_ + " not found next to lapsurgie-console nor on PATH"};
  std::vector<std::string> words{program};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) return Error{"cannot start " + program + ": " + std::strerror(errno)};
  if (child == 0) {
    // Only async-signal-safe calls between fork and exec. If the console
    // dies without stopping it (a crash, SIGKILL), the kernel sends the
    // child SIGTERM: a demo never leaves a patient side running.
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

std::optional<std::string> ChildProgram::ended() {
  if (pid_ > 0) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      ended_ = how_it_ended(name_, status);
      pid_ = -1;
    }
  }
  return ended_;
}

void ChildProgram::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(stop_grace_s_);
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

std::string ChildProgram::describe() const {
  return pid_ > 0 ? name_ + " (pid " + std::to_string(pid_) + "): " + command_ : name_ + " not running";
}

}  // namespace lapsurgie::app
