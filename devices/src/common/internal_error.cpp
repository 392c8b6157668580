#include "lapsurgie/devices/internal_error.hpp"

#include <atomic>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>

namespace lapsurgie::devices {
namespace {

std::atomic<std::uint64_t> g_count{0};
std::mutex g_mutex;  ///< guards g_handler (copied out, called outside the lock)
std::shared_ptr<const InternalErrorHandler> g_handler;

// Without a handler the message must still reach a person.
void write_to_stderr(const char* text) noexcept {
  std::fputs("lapsurgie: internal error: ", stderr);
  std::fputs(text, stderr);
  std::fputc('\n', stderr);
}

const char* what_of(const std::exception_ptr& current) noexcept {
  try {
    if (current) std::rethrow_exception(current);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
  }
  return "an exception that is not a std::exception";
}

}  // namespace

void set_internal_error_handler(InternalErrorHandler handler) {
  auto shared = handler ? std::make_shared<const InternalErrorHandler>(std::move(handler)) : nullptr;
  const std::lock_guard lock(g_mutex);
  g_handler = std::move(shared);
}

std::uint64_t internal_error_count() { return g_count.load(); }

void report_current_exception(const char* where, const char* detail) noexcept {
  g_count.fetch_add(1);
  const char* what = what_of(std::current_exception());
  std::shared_ptr<const InternalErrorHandler> handler;
  {
    const std::lock_guard lock(g_mutex);
    handler = g_handler;
  }
  try {
    std::string message = where != nullptr ? where : "devices";
    if (detail != nullptr) message.append(" ").append(detail);
    message.append(": ").append(what);
    if (handler) {
      (*handler)(message);
    } else {
      write_to_stderr(message.c_str());
    }
  } catch (...) {
    // Out of memory or a throwing handler: the count went up; say what we can.
    write_to_stderr(what);
  }
}

}  // namespace lapsurgie::devices
