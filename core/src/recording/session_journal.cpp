// The session journal (docs/recording.md "The bag and the journal
// (files)"): one JSON line per entry, written with one write(2) each under
// a mutex, fsync'd by a background thread every kSyncInterval.

#include "lapsurgie/recording/session_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

namespace lapsurgie::recording {

namespace {
constexpr const char* kKindNames[] = {"session",         "config",    "calibration", "event", "fault",
                                      "operator_action", "recording", "video",       "task"};

std::string quoted(const std::string& text) {
  // Invalid UTF-8 (a file name, a device's message) is replaced, never a reason to lose the line.
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

const char* to_string(JournalKind kind) { return kKindNames[static_cast<int>(kind)]; }

std::optional<JournalKind> journal_kind_from_string(const std::string& text) {
  for (int i = 0; i < static_cast<int>(std::size(kKindNames)); ++i)
    if (text == kKindNames[i]) return static_cast<JournalKind>(i);
  return std::nullopt;
}

std::string journal_line(const JournalEntry& entry) {
  // Written by hand to keep the documented key order (nlohmann::json sorts keys).
  std::string line = "{\"wall_ns\":" + std::to_string(entry.wall_ns);
  if (entry.loop_t >= 0.0) line += ",\"loop_t\":" + nlohmann::json(entry.loop_t).dump();
  line += ",\"kind\":" + quoted(to_string(entry.kind));
  if (!entry.arm.empty()) line += ",\"arm\":" + quoted(entry.arm);
  line += ",\"name\":" + quoted(entry.name) + ",\"message\":" + quoted(entry.message);
  if (!entry.detail.is_null() && !(entry.detail.is_object() && entry.detail.empty()))
    line += ",\"detail\":" + entry.detail.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return line + "}";
}

Expected<JournalEntry> parse_journal_line(const std::string& line) {
  const nlohmann::json json = nlohmann::json::parse(line, nullptr, false);
  if (json.is_discarded() || !json.is_object()) return Error{"not a JSON object"};
  JournalEntry entry;
  const auto wall = json.find("wall_ns");
  if (wall == json.end() || !wall->is_number_integer()) return Error{"\"wall_ns\" must be an integer"};
  entry.wall_ns = wall->get<std::int64_t>();
  if (const auto loop = json.find("loop_t"); loop != json.end()) {
    if (!loop->is_number()) return Error{"\"loop_t\" must be a number"};
    entry.loop_t = loop->get<double>();
  }
  const auto kind = json.find("kind");
  if (kind == json.end() || !kind->is_string()) return Error{"\"kind\" must be a text"};
  const auto parsed = journal_kind_from_string(kind->get<std::string>());
  if (!parsed) return Error{"unknown kind '" + kind->get<std::string>() + "'"};
  entry.kind = *parsed;
  for (const auto& [key, target, required] :
       {std::tuple<const char*, std::string*, bool>{"arm", &entry.arm, false},
        {"name", &entry.name, true},
        {"message", &entry.message, false}}) {
    const auto value = json.find(key);
    if (value == json.end()) {
      if (required) return Error{std::string("\"") + key + "\" is missing"};
      continue;
    }
    if (!value->is_string()) return Error{std::string("\"") + key + "\" must be a text"};
    *target = value->get<std::string>();
  }
  if (const auto detail = json.find("detail"); detail != json.end()) {
    if (!detail->is_object()) return Error{"\"detail\" must be an object"};
    entry.detail = *detail;
  }
  return entry;
}

struct SessionJournal::State {
  std::filesystem::path file;
  int fd = -1;
  mutable std::mutex mutex;  // the file's order of lines, the listeners, the counters
  std::vector<std::function<void(const JournalEntry&)>> listeners;
  std::uint64_t entries = 0;
  std::uint64_t failures = 0;
  std::optional<std::string> failed;
  std::atomic<bool> dirty{false};
  std::mutex sync_mutex;  // the sync thread's wake-up
  std::condition_variable wake;
  bool stopping = false;
  std::thread syncer;

  void note_failure(const std::string& what) {  // under `mutex`
    ++failures;
    if (!failed) failed = "journal " + file.string() + ": " + what;
  }

  void sync_now() {
    if (!dirty.exchange(false) || fd < 0) return;
    if (::fsync(fd) != 0) {
      const std::string reason = std::strerror(errno);
      const std::lock_guard lock(mutex);
      note_failure("fsync: " + reason);
    }
  }

  void run() {
    std::unique_lock lock(sync_mutex);
    while (!stopping) {
      wake.wait_for(lock, kSyncInterval, [this] { return stopping; });
      lock.unlock();
      sync_now();
      lock.lock();
    }
  }
};

SessionJournal::SessionJournal(std::unique_ptr<State> state) : state_(std::move(state)) {
  state_->syncer = std::thread([s = state_.get()] { s->run(); });
}

SessionJournal::~SessionJournal() {
  {
    const std::lock_guard lock(state_->sync_mutex);
    state_->stopping = true;
  }
  state_->wake.notify_all();
  state_->syncer.join();
  state_->sync_now();
  ::close(state_->fd);
}

Expected<std::unique_ptr<SessionJournal>> SessionJournal::open(const std::filesystem::path& file) {
  if (file.empty()) return Error{"journal: no file given"};
  std::error_code ec;
  if (file.has_parent_path()) {
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) return Error{"journal " + file.string() + ": cannot create its directory: " + ec.message()};
  }
  // 0600: a session's journal names its operator's actions and configuration.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) return Error{"journal " + file.string() + ": cannot open: " + std::strerror(errno)};
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    return Error{"journal " + file.string() + ": not a regular file"};
  }
  // A torn last line of an earlier writer stays a line of its own.
  if (info.st_size > 0) {
    char last = '\n';
    if (::pread(fd, &last, 1, info.st_size - 1) == 1 && last != '\n' && ::write(fd, "\n", 1) != 1) {
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return Error{"journal " + file.string() + ": cannot end the torn last line: " + reason};
    }
  }
  auto state = std::make_unique<State>();
  state->file = file;
  state->fd = fd;
  return std::unique_ptr<SessionJournal>(new SessionJournal(std::move(state)));
}

std::filesystem::path SessionJournal::default_file() {
  std::filesystem::path base;
  if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && xdg[0] == '/') {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home != nullptr && home[0] != '\0') {
    base = std::filesystem::path(home) / ".local" / "state";
  } else {
    base = std::filesystem::temp_directory_path();
  }
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  ::localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  return base / "lapsurgie" / "journal" /
         ("session-" + std::string(stamp) + "-" + std::to_string(::getpid()) + ".jsonl");
}

void SessionJournal::append(JournalEntry entry) {
  if (entry.wall_ns == 0) entry.wall_ns = now_ns();
  const std::string line = journal_line(entry) + "\n";
  const std::lock_guard lock(state_->mutex);
  // One write(2) for the whole line (O_APPEND): a kill leaves at most a torn last line.
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(state_->fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      state_->note_failure(std::string("write: ") + (n < 0 ? std::strerror(errno) : "nothing written"));
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (done == line.size()) {
    ++state_->entries;
    state_->dirty = true;
  }
  // In the file's order; a listener must not append (it would wait for this lock).
  for (const auto& listener : state_->listeners) listener(entry);
}

void SessionJournal::add_listener(std::function<void(const JournalEntry&)> listener) {
  const std::lock_guard lock(state_->mutex);
  state_->listeners.push_back(std::move(listener));
}

void SessionJournal::sync() { state_->sync_now(); }

const std::filesystem::path& SessionJournal::file() const { return state_->file; }

std::uint64_t SessionJournal::entries() const {
  const std::lock_guard lock(state_->mutex);
  return state_->entries;
}

std::optional<std::string> SessionJournal::failed() const {
  const std::lock_guard lock(state_->mutex);
  if (!state_->failed) return std::nullopt;
  if (state_->failures > 1)
    return *state_->failed + " (" + std::to_string(state_->failures - 1) + " more failures since)";
  return state_->failed;
}

Expected<SessionJournal::Contents> SessionJournal::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{"journal " + file.string() + ": cannot open: " + std::strerror(errno)};
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  Contents contents;
  std::size_t start = 0;
  std::size_t number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    const bool complete = end != std::string::npos;
    if (!complete) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto entry = parse_journal_line(line);
    if (entry) {
      contents.entries.push_back(std::move(entry).value());
    } else if (!complete || nlohmann::json::parse(line, nullptr, false).is_discarded()) {
      // Torn by a kill mid-write: the last line, or an earlier session's last
      // line in a file appended to again (open() ended it with a newline).
      ++contents.skipped_lines;
    } else {
      return Error{"journal " + file.string() + ": line " + std::to_string(number) + ": " + entry.error().message};
    }
  }
  return contents;
}

}  // namespace lapsurgie::recording
