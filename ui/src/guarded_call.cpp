#include "lapsurgie/ui/guarded_call.hpp"

#include <cstdio>
#include <exception>
#include <string>

namespace lapsurgie::ui {

std::optional<QString> guarded_call(devices::ConsoleControl& control, const char* what,
                                    const std::function<void()>& action) noexcept {
  std::string problem;
  try {
    action();
    return std::nullopt;
  } catch (const std::exception& error) {
    problem = std::string(what) + ": " + error.what();
  } catch (...) {
    problem = std::string(what) + ": an unknown exception";
  }
  std::fprintf(stderr, "lapsurgie-console: internal error in the window: %s\n", problem.c_str());
  try {
    control.report_internal_error(problem);
  } catch (...) {
    // Reporting failed too (out of memory): the loop's own checks still
    // hold the arms when the GUI stops sending its heartbeats.
    std::fprintf(stderr, "lapsurgie-console: the internal error could not be told to the loop\n");
  }
  return QString::fromStdString(problem);
}

}  // namespace lapsurgie::ui
