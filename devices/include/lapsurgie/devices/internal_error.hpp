#pragma once
// The devices' exception boundaries. Code that a library thread calls back
// (a DDS listener, a GStreamer appsink callback or pad probe, a video
// supervisor thread) must never let an exception reach std::terminate: it is
// caught where the library called in, counted, and handed to one
// process-wide handler the owner sets (the console forwards it to the loop,
// which latches internal_error and stops publishing).

#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace lapsurgie::devices {

/// Receives "<where>: <what>", on the thread of the callback that threw,
/// possibly on several threads at once. Must not throw (if it does, the
/// exception is dropped and written to stderr).
using InternalErrorHandler = std::function<void(const std::string& what)>;

/// Process-wide; replaces the previous handler. An empty one restores the
/// default, which writes the message to stderr. Any thread.
void set_internal_error_handler(InternalErrorHandler handler);

/// Exceptions caught at the devices' boundaries since the process started.
[[nodiscard]] std::uint64_t internal_error_count();

/// For the boundaries themselves: call from inside a catch block. Counts the
/// exception being handled and reports "<where> <detail>: <what>" (detail
/// may be null). Never throws, allocates only to build the message.
void report_current_exception(const char* where, const char* detail = nullptr) noexcept;

/// Runs f(); an exception leaving it is reported with `where` and swallowed.
/// Returns whether f() returned normally.
template <typename F>
bool run_guarded(const char* where, F&& f) noexcept {
  try {
    std::forward<F>(f)();
    return true;
  } catch (...) {
    report_current_exception(where);
    return false;
  }
}

}  // namespace lapsurgie::devices
