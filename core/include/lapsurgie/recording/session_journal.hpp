#pragma once
// The always-on session journal (docs/recording.md "Journal"): every
// supervisor event, operator action, configuration and calibration in use
// and fault, appended as one JSON line each to a file that is durable
// within 1 s: each append is written to the file at once (a killed process
// loses nothing written), and a background thread fsyncs at least every
// kSyncInterval (power loss loses at most that).
//
// append() is for any thread except the loop's (it takes a mutex and
// writes); the loop's events reach it through the session's poll().

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::recording {

/// What a journal line is about.
enum class JournalKind {
  session,      ///< start and end of the session, the program and its arguments
  config,       ///< a configuration in use (its file and content)
  calibration,  ///< a calibration in use (RCM ports, registration)
  event,        ///< a supervisor event (latches false)
  fault,        ///< a supervisor event that latches, or an internal error
  operator_action,  ///< engage, disengage, acknowledge, scale, pedals from the keyboard …
  recording,    ///< a recording started or stopped, and why
  video,        ///< the video source's events (stalled, lost …)
  task,         ///< the study task's events (grasp, placed, errors)
};
[[nodiscard]] const char* to_string(JournalKind kind);
[[nodiscard]] std::optional<JournalKind> journal_kind_from_string(const std::string& text);

struct JournalEntry {
  std::int64_t wall_ns = 0;  ///< system clock, ns since the epoch (0: filled in by append)
  double loop_t = -1.0;      ///< s, the loop clock; < 0: not from the loop
  JournalKind kind = JournalKind::event;
  std::string arm;      ///< "left", "right" or "" (console-wide)
  std::string name;     ///< machine name: "master_stale", "engage", "session_start" …
  std::string message;  ///< for people
  nlohmann::json detail = nlohmann::json::object();  ///< kind-specific (a config's content …)
};

/// One line: {"wall_ns", "loop_t"?, "kind", "arm"?, "name", "message", "detail"?}.
[[nodiscard]] std::string journal_line(const JournalEntry& entry);
/// Parses one line; an error names what is wrong.
[[nodiscard]] Expected<JournalEntry> parse_journal_line(const std::string& line);

class SessionJournal {
 public:
  static constexpr std::chrono::milliseconds kSyncInterval{250};
  /// Creates (appends to) `file`, making its directory; an error names the file.
  static Expected<std::unique_ptr<SessionJournal>> open(const std::filesystem::path& file);
  /// The default file of a session started now:
  /// $XDG_STATE_HOME (or ~/.local/state)/lapsurgie/journal/session-YYYYMMDD-HHMMSS-<pid>.jsonl.
  [[nodiscard]] static std::filesystem::path default_file();
  ~SessionJournal();
  SessionJournal(const SessionJournal&) = delete;
  SessionJournal& operator=(const SessionJournal&) = delete;

  /// Writes the line now; wall_ns 0 is set to now. Listeners hear it
  /// afterwards (the recorder puts it in the bag). Errors after the first
  /// are counted, not repeated: failed() says so.
  void append(JournalEntry entry);
  /// Called after every append, on the appending thread; must not block.
  void add_listener(std::function<void(const JournalEntry&)> listener);
  /// fsyncs now (the sync thread does it every kSyncInterval anyway).
  void sync();
  [[nodiscard]] const std::filesystem::path& file() const;
  [[nodiscard]] std::uint64_t entries() const;
  /// The first write or sync failure, if any.
  [[nodiscard]] std::optional<std::string> failed() const;

  /// Every line of a journal file; a torn last line (a kill mid-write) is skipped and counted.
  struct Contents {
    std::vector<JournalEntry> entries;
    std::size_t skipped_lines = 0;
  };
  static Expected<Contents> read(const std::filesystem::path& file);

 private:
  struct State;
  explicit SessionJournal(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace lapsurgie::recording
