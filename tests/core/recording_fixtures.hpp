#pragma once
// Helpers of the recording tests: a fresh directory per test, a file's text,
// rows counted with SQLite's C API (independently of BagReader).

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lapsurgie::recording::testing {

namespace fs = std::filesystem;

inline fs::path fresh_directory(const std::string& prefix) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path directory =
      fs::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()) + "-" + info->name());
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Rows of a query's first column as text, read with the C API directly.
inline std::vector<std::string> query_texts(const fs::path& file, const std::string& sql) {
  std::vector<std::string> rows;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << file;
    sqlite3_close(db);
    return rows;
  }
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
  } else {
    while (sqlite3_step(statement) == SQLITE_ROW) {
      const auto* text = sqlite3_column_text(statement, 0);
      rows.emplace_back(text == nullptr ? "<null>" : reinterpret_cast<const char*>(text));
    }
  }
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return rows;
}

inline std::int64_t query_int(const fs::path& file, const std::string& sql) {
  const auto rows = query_texts(file, sql);
  if (rows.size() != 1) {
    ADD_FAILURE() << sql << " on " << file << ": " << rows.size() << " rows";
    return -1;
  }
  return std::stoll(rows[0]);
}

}  // namespace lapsurgie::recording::testing
