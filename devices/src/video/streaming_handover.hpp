#pragma once
// GStreamer runs our callbacks (appsink, pad probes, signals) on its pooled
// streaming threads, and hands them the work through GLib's own futex-based
// locks and queues. ThreadSanitizer sees none of that (GLib and GStreamer
// are not instrumented), so all that our setup thread wrote before a
// pipeline started looks unsynchronised with the callbacks. These two calls
// state the hand-over GStreamer really makes: the setup thread publishes an
// object once it is ready and before the pipeline may call into it; every
// callback receives it first. They are no-ops outside ThreadSanitizer builds
// (the tsan preset: tests/sanitizers/README.md).
#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace lapsurgie::devices::video::detail {

inline void publish_to_streaming_threads([[maybe_unused]] const void* object) {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(const_cast<void*>(object));
#endif
}

inline void receive_on_streaming_thread([[maybe_unused]] const void* object) {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(const_cast<void*>(object));
#endif
}

}  // namespace lapsurgie::devices::video::detail
