#pragma once
// The small part of SQLite's C API the bag writer and reader use (private
// to core/src/recording): a connection, prepared statements, errors that
// name the file.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace lapsurgie::recording::detail {

class SqliteStatement {
 public:
  SqliteStatement() = default;
  SqliteStatement(sqlite3* db, sqlite3_stmt* statement) : db_(db), statement_(statement) {}
  SqliteStatement(SqliteStatement&& other) noexcept;
  SqliteStatement& operator=(SqliteStatement&& other) noexcept;
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  ~SqliteStatement();

  // Bind failures (a wrong index) surface at step().
  SqliteStatement& bind(int index, std::int64_t value);
  SqliteStatement& bind(int index, const std::string& value);
  /// The bytes are copied only when SQLite needs them after step (never here).
  SqliteStatement& bind_blob(int index, std::span<const std::uint8_t> bytes);

  /// true: a row is ready; false: done. The message is SQLite's.
  Expected<bool> step();
  /// Steps to the end and resets for the next use.
  Expected<void> run();
  void reset();

  [[nodiscard]] std::int64_t column_int64(int column) const;
  [[nodiscard]] std::string column_text(int column) const;
  [[nodiscard]] std::vector<std::uint8_t> column_blob(int column) const;

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* statement_ = nullptr;
};

class SqliteFile {
 public:
  /// Creates a new file (refused if it exists) read-write.
  static Expected<SqliteFile> create(const std::filesystem::path& file);
  /// Opens an existing file read-only (a WAL file beside it is read too).
  static Expected<SqliteFile> open_read_only(const std::filesystem::path& file);

  SqliteFile(SqliteFile&& other) noexcept;
  SqliteFile& operator=(SqliteFile&& other) noexcept;
  SqliteFile(const SqliteFile&) = delete;
  SqliteFile& operator=(const SqliteFile&) = delete;
  ~SqliteFile();

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] Expected<SqliteStatement> prepare(const std::string& sql) const;
  /// Runs statements without results; the message names the file.
  Expected<void> execute(const std::string& sql);
  /// Closes now; the message names the file. Idempotent.
  Expected<void> close();
  /// "FILE: SQLite: <what SQLite says>".
  [[nodiscard]] Error error(const std::string& what) const;

 private:
  SqliteFile(sqlite3* db, std::filesystem::path file) : db_(db), file_(std::move(file)) {}
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
};

}  // namespace lapsurgie::recording::detail
