#pragma once
// The thin layer over SQLite's C API the study database uses (private to
// core/src/study): a connection with the study's pragmas, prepared
// statements, transactions and the versioned schema (docs/study.md).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/study/study_types.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace lapsurgie::study::sqlite_detail {

class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* statement) : db_(db), statement_(statement) {}
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);

  /// true: a row is ready; false: done.
  Expected<bool> step();
  /// Steps to the end (a write).
  Expected<void> run();

  [[nodiscard]] std::int64_t column_int64(int column) const;
  [[nodiscard]] double column_double(int column) const;
  [[nodiscard]] std::string column_text(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* statement_;
};

class Connection {
 public:
  /// Opens (creating) `file` read-write; refuses a read-only one.
  static Expected<Connection> open(const std::filesystem::path& file);
  /// WAL, synchronous=FULL and foreign keys on (docs/study.md).
  Expected<void> use_study_pragmas();

  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  /// "study database FILE", the start of every message.
  [[nodiscard]] std::string where() const;

  [[nodiscard]] Expected<Statement> prepare(const std::string& sql) const;
  /// Runs statements without results; the message names the file.
  Expected<void> execute(const std::string& sql);
  /// BEGIN IMMEDIATE, `body`, COMMIT; ROLLBACK when body refuses.
  Expected<void> transaction(const std::function<Expected<void>()>& body);
  /// The last failure was a CHECK, UNIQUE, NOT NULL or FOREIGN KEY constraint.
  [[nodiscard]] bool last_was_constraint() const;

 private:
  Connection(sqlite3* db, std::filesystem::path file) : db_(db), file_(std::move(file)) {}
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
};

/// Creates the schema on a fresh file; refuses a newer version or a file that
/// is some other program's SQLite database. Returns the file's version.
Expected<int> prepare_schema(Connection& db, int version);

/// One study's rows in the order they were inserted (rowid).
Expected<StudyData> load_study(const Connection& db, std::int64_t study);

}  // namespace lapsurgie::study::sqlite_detail
