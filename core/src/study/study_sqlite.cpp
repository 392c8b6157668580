// SQLite under the study database (docs/study.md, "The study database and
// its files"): the connection's pragmas, prepared statements, transactions,
// the schema of version 1 and reading a study back in insertion order.

#include "study_sqlite.hpp"

#include <sqlite3.h>

#include <utility>

namespace lapsurgie::study::sqlite_detail {
namespace {

// PRAGMA application_id: "LAPS", so that another program's SQLite file with
// a user_version is not taken for a study database.
constexpr int kApplicationId = 0x4C415053;

// Version 1. The CHECKs repeat the CSV rules so that no other writer (the
// sqlite3 shell, a script) can store what the CSV reader would refuse.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE studies(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE CHECK(length(name) BETWEEN 1 AND 200),
  seed INTEGER NOT NULL,
  training_trials INTEGER NOT NULL CHECK(training_trials >= 0),
  official_trials INTEGER NOT NULL CHECK(official_trials >= 1)
);
CREATE TABLE participants(
  id INTEGER PRIMARY KEY,
  study INTEGER NOT NULL REFERENCES studies(id),
  code TEXT NOT NULL CHECK(length(code) BETWEEN 1 AND 32 AND code NOT GLOB '*[^A-Za-z0-9_-]*'),
  grp TEXT NOT NULL CHECK(grp IN ('novice', 'surgeon')),
  platform_order TEXT NOT NULL CHECK(platform_order IN (
    'Humanoid,dVRK,Manual', 'Humanoid,Manual,dVRK', 'dVRK,Humanoid,Manual',
    'dVRK,Manual,Humanoid', 'Manual,Humanoid,dVRK', 'Manual,dVRK,Humanoid')),
  UNIQUE(study, code),
  UNIQUE(id, study)
);
CREATE TABLE trials(
  id INTEGER PRIMARY KEY,
  study INTEGER NOT NULL REFERENCES studies(id),
  participant INTEGER NOT NULL,
  platform TEXT NOT NULL CHECK(platform IN ('Humanoid', 'dVRK', 'Manual')),
  official INTEGER NOT NULL CHECK(official IN (0, 1)),
  number INTEGER NOT NULL CHECK(number >= 1),
  time_s REAL NOT NULL CHECK(time_s > 0 AND time_s <= 1.7976931348623157e308),
  failed_pickup INTEGER NOT NULL CHECK(failed_pickup >= 0),
  stretch_pegs INTEGER NOT NULL CHECK(stretch_pegs >= 0),
  stretch_handoff INTEGER NOT NULL CHECK(stretch_handoff >= 0),
  drop_ring INTEGER NOT NULL CHECK(drop_ring >= 0),
  collision INTEGER NOT NULL CHECK(collision >= 0),
  straw INTEGER NOT NULL CHECK(straw >= 0),
  recorded_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  FOREIGN KEY(participant, study) REFERENCES participants(id, study),
  UNIQUE(participant, platform, official, number)
);
CREATE TABLE questionnaires(
  id INTEGER PRIMARY KEY,
  study INTEGER NOT NULL REFERENCES studies(id),
  participant INTEGER NOT NULL,
  platform TEXT NOT NULL CHECK(platform IN ('Humanoid', 'dVRK', 'Manual')),
  mental REAL NOT NULL CHECK(mental BETWEEN 1 AND 10),
  physical REAL NOT NULL CHECK(physical BETWEEN 1 AND 10),
  accuracy REAL NOT NULL CHECK(accuracy BETWEEN 1 AND 10),
  feedback REAL NOT NULL CHECK(feedback BETWEEN 1 AND 10),
  overall REAL NOT NULL CHECK(overall BETWEEN 1 AND 10),
  recorded_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  FOREIGN KEY(participant, study) REFERENCES participants(id, study),
  UNIQUE(participant, platform)
);
CREATE INDEX trials_by_study ON trials(study);
CREATE INDEX questionnaires_by_study ON questionnaires(study);
)sql";

Error sqlite_error(sqlite3* db) { return Error{std::string("SQLite: ") + sqlite3_errmsg(db)}; }

}  // namespace

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), statement_(std::exchange(other.statement_, nullptr)) {}
Statement::~Statement() { sqlite3_finalize(statement_); }

// Bind failures (a wrong index) surface at step() as SQLITE_RANGE/MISUSE.
Statement& Statement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(statement_, index, value);
  return *this;
}
Statement& Statement::bind(int index, double value) {
  sqlite3_bind_double(statement_, index, value);
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                    SQLITE_TRANSIENT);
  return *this;
}

Expected<bool> Statement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return sqlite_error(db_);
}

Expected<void> Statement::run() {
  for (;;) {
    auto row = step();
    if (!row) return row.error();
    if (!*row) return {};
  }
}

std::int64_t Statement::column_int64(int column) const {
  return sqlite3_column_int64(statement_, column);
}
double Statement::column_double(int column) const { return sqlite3_column_double(statement_, column); }
std::string Statement::column_text(int column) const {
  const auto* text = sqlite3_column_text(statement_, column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)));
}

Expected<Connection> Connection::open(const std::filesystem::path& file) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                                 nullptr);
  Connection db(raw, file);
  if (rc != SQLITE_OK)
    return Error{db.where() + ": cannot open: " +
                 (raw != nullptr ? sqlite3_errmsg(raw) : sqlite3_errstr(rc))};
  sqlite3_extended_result_codes(raw, 1);
  // Another program (the console and lapsurgie-study) may hold the write lock briefly.
  sqlite3_busy_timeout(raw, 5000);
  if (sqlite3_db_readonly(raw, "main") == 1)
    return Error{db.where() + ": the file is read-only (a study database is written to)"};
  return db;
}

Expected<void> Connection::use_study_pragmas() {
  {
    auto mode = prepare("PRAGMA journal_mode=WAL");
    if (!mode) return Error{mode.error().message + " (is it an SQLite file?)"};
    auto row = mode.value().step();
    if (!row) return Error{where() + ": " + row.error().message};
    if (!*row || mode.value().column_text(0) != "wal")
      return Error{where() + ": cannot switch to WAL (journal mode '" +
                   (*row ? mode.value().column_text(0) : std::string()) + "')"};
  }
  // FULL: each commit fsyncs the WAL, so a committed trial survives power loss
  // (NORMAL in WAL mode would only survive a crash of the program).
  if (auto ok = execute("PRAGMA foreign_keys=ON; PRAGMA synchronous=FULL;"); !ok)
    return ok.error();
  return {};
}

Connection::Connection(Connection&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), file_(std::move(other.file_)) {}
Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    sqlite3_close(db_);
    db_ = std::exchange(other.db_, nullptr);
    file_ = std::move(other.file_);
  }
  return *this;
}
Connection::~Connection() { sqlite3_close(db_); }

std::string Connection::where() const { return "study database " + file_.string(); }

Expected<Statement> Connection::prepare(const std::string& sql) const {
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &statement, nullptr) !=
      SQLITE_OK) {
    sqlite3_finalize(statement);
    return Error{where() + ": " + sqlite_error(db_).message};
  }
  return Statement(db_, statement);
}

Expected<void> Connection::execute(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    Error error{where() + ": SQLite: " + (message != nullptr ? message : sqlite3_errmsg(db_))};
    sqlite3_free(message);
    return error;
  }
  return {};
}

Expected<void> Connection::transaction(const std::function<Expected<void>()>& body) {
  if (auto ok = execute("BEGIN IMMEDIATE"); !ok) return ok;
  auto result = body();
  if (!result) {
    (void)execute("ROLLBACK");
    return result;
  }
  if (auto ok = execute("COMMIT"); !ok) {
    (void)execute("ROLLBACK");
    return ok;
  }
  return {};
}

bool Connection::last_was_constraint() const {
  return (sqlite3_extended_errcode(db_) & 0xff) == SQLITE_CONSTRAINT;
}

Expected<int> prepare_schema(Connection& db, int version) {
  auto read_int = [&](const std::string& sql) -> Expected<std::int64_t> {
    auto statement = db.prepare(sql);
    if (!statement) return statement.error();
    auto row = statement.value().step();
    if (!row) return Error{db.where() + ": " + row.error().message};
    return *row ? statement.value().column_int64(0) : 0;
  };
  auto found = read_int("PRAGMA user_version");
  if (!found) return Error{found.error().message + " (is it an SQLite file?)"};
  auto application = read_int("PRAGMA application_id");
  if (!application) return application.error();
  auto tables = read_int("SELECT count(*) FROM sqlite_master");
  if (!tables) return tables.error();
  if (*found == 0 && (*tables != 0 || *application != 0))
    return Error{db.where() + ": not a study database (an SQLite file with other tables)"};
  if (*found != 0 && *application != kApplicationId)
    return Error{db.where() + ": not a study database (application_id " +
                 std::to_string(*application) + ")"};
  if (*found > version)
    return Error{db.where() + ": schema version " + std::to_string(*found) +
                 " is newer than this build's " + std::to_string(version) +
                 " (use a newer LapSurgie)"};
  // Only a file known to be ours (or empty) is switched to WAL.
  if (auto ok = db.use_study_pragmas(); !ok) return ok.error();
  if (*found == 0) {
    bool created_elsewhere = false;
    auto ok = db.transaction([&]() -> Expected<void> {
      // Another program may have created it between our look and our lock.
      auto now = read_int("PRAGMA user_version");
      if (!now) return now.error();
      if (*now != 0) {
        created_elsewhere = true;
        return {};
      }
      return db.execute(std::string(kSchemaV1) + "PRAGMA application_id=" +
                        std::to_string(kApplicationId) + "; PRAGMA user_version=" +
                        std::to_string(version) + ";");
    });
    if (!ok) return ok.error();
    if (created_elsewhere) return prepare_schema(db, version);
    return version;
  }
  // Version 1 is the first: nothing older to migrate yet.
  return static_cast<int>(*found);
}

Expected<StudyData> load_study(const Connection& db, std::int64_t study) {
  StudyData data;
  auto participants = db.prepare(
      "SELECT code, grp FROM participants WHERE study = ?1 ORDER BY id");
  if (!participants) return participants.error();
  participants.value().bind(1, study);
  for (;;) {
    auto row = participants.value().step();
    if (!row) return Error{db.where() + ": " + row.error().message};
    if (!*row) break;
    Participant participant;
    participant.code = participants.value().column_text(0);
    participant.group = parse_group(participants.value().column_text(1)).value_or(Group::novice);
    data.participants.push_back(std::move(participant));
  }
  auto trials = db.prepare(
      "SELECT p.code, t.platform, t.official, t.number, t.time_s, t.failed_pickup, t.stretch_pegs,"
      " t.stretch_handoff, t.drop_ring, t.collision, t.straw FROM trials t"
      " JOIN participants p ON p.id = t.participant WHERE t.study = ?1 ORDER BY t.id");
  if (!trials) return trials.error();
  trials.value().bind(1, study);
  for (;;) {
    auto row = trials.value().step();
    if (!row) return Error{db.where() + ": " + row.error().message};
    if (!*row) break;
    const Statement& s = trials.value();
    Trial trial;
    trial.participant = s.column_text(0);
    trial.platform = parse_platform(s.column_text(1)).value_or(Platform::humanoid);
    trial.official = s.column_int64(2) != 0;
    trial.number = static_cast<int>(s.column_int64(3));
    trial.time_s = s.column_double(4);
    for (std::size_t e = 0; e < trial.errors.size(); ++e)
      trial.errors[e] = static_cast<int>(s.column_int64(static_cast<int>(5 + e)));
    data.trials.push_back(std::move(trial));
  }
  auto questionnaires = db.prepare(
      "SELECT p.code, q.platform, q.mental, q.physical, q.accuracy, q.feedback, q.overall"
      " FROM questionnaires q JOIN participants p ON p.id = q.participant"
      " WHERE q.study = ?1 ORDER BY q.id");
  if (!questionnaires) return questionnaires.error();
  questionnaires.value().bind(1, study);
  for (;;) {
    auto row = questionnaires.value().step();
    if (!row) return Error{db.where() + ": " + row.error().message};
    if (!*row) break;
    const Statement& s = questionnaires.value();
    Questionnaire questionnaire;
    questionnaire.participant = s.column_text(0);
    questionnaire.platform = parse_platform(s.column_text(1)).value_or(Platform::humanoid);
    for (std::size_t item = 0; item < questionnaire.scores.size(); ++item)
      questionnaire.scores[item] = s.column_double(static_cast<int>(2 + item));
    data.questionnaires.push_back(std::move(questionnaire));
  }
  return data;
}

}  // namespace lapsurgie::study::sqlite_detail
