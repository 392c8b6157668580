#pragma once
// What the console's Record button asks of the application (docs/recording.md
// "Review"): plain C++, so that the ui only forwards. The application
// implements it with its session recorder.

#include <cstdint>
#include <string>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::ui::review {

/// The recording as the indicator shows it.
struct RecordingIndicator {
  bool recording = false;
  std::string directory;       ///< the current (or last) recording's directory
  double seconds = 0.0;        ///< since this recording started
  std::uint64_t messages = 0;  ///< written to the bag so far
  /// Why the last recording stopped by itself (disk full, write error); ""
  /// while recording and after a stop the operator asked for.
  std::string stopped_reason;
};

struct RecordingActions {
  virtual ~RecordingActions();
  /// Starts a recording; returns its directory, or why it did not start.
  virtual Expected<std::string> start_recording() = 0;
  virtual void stop_recording() = 0;
  [[nodiscard]] virtual RecordingIndicator status() const = 0;
};

}  // namespace lapsurgie::ui::review
