// SQLite connections and statements for the bag (docs/recording.md
// "The bag and the journal (files)").

#include "recording/sqlite_file.hpp"

#include <sqlite3.h>

#include <system_error>
#include <utility>

namespace lapsurgie::recording::detail {

SqliteStatement::SqliteStatement(SqliteStatement&& other) noexcept
    : db_(other.db_), statement_(std::exchange(other.statement_, nullptr)) {}
SqliteStatement& SqliteStatement::operator=(SqliteStatement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(statement_);
    db_ = other.db_;
    statement_ = std::exchange(other.statement_, nullptr);
  }
  return *this;
}
SqliteStatement::~SqliteStatement() { sqlite3_finalize(statement_); }

SqliteStatement& SqliteStatement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(statement_, index, value);
  return *this;
}
SqliteStatement& SqliteStatement::bind(int index, const std::string& value) {
  sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  return *this;
}
SqliteStatement& SqliteStatement::bind_blob(int index, std::span<const std::uint8_t> bytes) {
  // SQLITE_STATIC: the caller's bytes outlive step(); an empty blob is still a blob (NOT NULL).
  static const std::uint8_t kEmpty = 0;
  const void* data = bytes.empty() ? static_cast<const void*>(&kEmpty) : bytes.data();
  sqlite3_bind_blob64(statement_, index, data, bytes.size(), SQLITE_STATIC);
  return *this;
}

Expected<bool> SqliteStatement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return Error{std::string("SQLite: ") + sqlite3_errmsg(db_)};
}

Expected<void> SqliteStatement::run() {
  for (;;) {
    auto row = step();
    if (!row) {
      reset();
      return row.error();
    }
    if (!*row) break;
  }
  reset();
  return {};
}

void SqliteStatement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

std::int64_t SqliteStatement::column_int64(int column) const {
  return sqlite3_column_int64(statement_, column);
}
std::string SqliteStatement::column_text(int column) const {
  const auto* text = sqlite3_column_text(statement_, column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)));
}
std::vector<std::uint8_t> SqliteStatement::column_blob(int column) const {
  const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_, column));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(statement_, column));
  if (bytes == nullptr) return {};
  return std::vector<std::uint8_t>(bytes, bytes + size);
}

namespace {
Expected<void> open_with(const std::filesystem::path& file, int flags, sqlite3** raw) {
  const int rc = sqlite3_open_v2(file.c_str(), raw, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string message = file.string() + ": cannot open: " +
                          (*raw != nullptr ? sqlite3_errmsg(*raw) : sqlite3_errstr(rc));
    sqlite3_close(*raw);
    *raw = nullptr;
    return Error{message};
  }
  sqlite3_extended_result_codes(*raw, 1);
  return {};
}
}  // namespace

Expected<SqliteFile> SqliteFile::create(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec))
    return Error{file.string() + ": already exists (a bag file is never overwritten)"};
  sqlite3* raw = nullptr;
  if (auto opened = open_with(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, &raw); !opened)
    return opened.error();
  return SqliteFile(raw, file);
}

Expected<SqliteFile> SqliteFile::open_read_only(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return Error{file.string() + ": no such file"};
  sqlite3* raw = nullptr;
  if (auto opened = open_with(file, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, &raw); !opened)
    return opened.error();
  // A writer of another process may hold the lock for a moment (a commit).
  sqlite3_busy_timeout(raw, 2000);
  return SqliteFile(raw, file);
}

SqliteFile::SqliteFile(SqliteFile&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), file_(std::move(other.file_)) {}
SqliteFile& SqliteFile::operator=(SqliteFile&& other) noexcept {
  if (this != &other) {
    sqlite3_close(db_);
    db_ = std::exchange(other.db_, nullptr);
    file_ = std::move(other.file_);
  }
  return *this;
}
SqliteFile::~SqliteFile() { sqlite3_close(db_); }

Error SqliteFile::error(const std::string& what) const {
  return Error{file_.string() + ": " + what + ": SQLite: " + (db_ != nullptr ? sqlite3_errmsg(db_) : "closed")};
}

Expected<SqliteStatement> SqliteFile::prepare(const std::string& sql) const {
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &statement, nullptr) != SQLITE_OK) {
    sqlite3_finalize(statement);
    return error("cannot prepare \"" + sql + "\"");
  }
  return SqliteStatement(db_, statement);
}

Expected<void> SqliteFile::execute(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    Error failure{file_.string() + ": \"" + sql + "\": SQLite: " +
                  (message != nullptr ? message : sqlite3_errmsg(db_))};
    sqlite3_free(message);
    return failure;
  }
  return {};
}

Expected<void> SqliteFile::close() {
  if (db_ == nullptr) return {};
  if (sqlite3_close(db_) != SQLITE_OK) return error("cannot close");
  db_ = nullptr;
  return {};
}

}  // namespace lapsurgie::recording::detail
