// The study database (docs/study.md, "The study database and its files").
// WAL with synchronous=FULL: every commit is on the disk (fsync of the WAL)
// before the call returns, so a committed trial survives a kill -9 and a
// power loss. The schema and its CHECKs are in study_sqlite.cpp.

#include "lapsurgie/study/study_database.hpp"

#include <sqlite3.h>

#include <cmath>
#include <random>
#include <utility>

#include "study_sqlite.hpp"

namespace lapsurgie::study {

using sqlite_detail::Connection;
using sqlite_detail::Statement;

struct StudyDatabase::Impl {
  Connection db;
  int version = 0;
};

namespace {

std::string order_text(const std::array<Platform, 3>& order) {
  return std::string(key(order[0])) + "," + std::string(key(order[1])) + "," +
         std::string(key(order[2]));
}

std::optional<std::array<Platform, 3>> parse_order(const std::string& text) {
  std::array<Platform, 3> order{};
  std::size_t start = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t comma = k < 2 ? text.find(',', start) : text.size();
    if (comma == std::string::npos) return std::nullopt;
    auto platform = parse_platform(std::string_view(text).substr(start, comma - start));
    if (!platform) return std::nullopt;
    order[k] = *platform;
    start = comma + 1;
  }
  return order;
}

bool valid_code(const std::string& code) {
  if (code.empty() || code.size() > 32) return false;
  for (char c : code)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '-'))
      return false;
  return true;
}

std::string describe(const Trial& trial) {
  return "participant '" + trial.participant + "' " + std::string(key(trial.platform)) + " " +
         (trial.official ? "official" : "training") + " trial " + std::to_string(trial.number);
}

Expected<void> check_trial(const Trial& trial) {
  if (!(std::isfinite(trial.time_s) && trial.time_s > 0.0))
    return Error{describe(trial) + ": time_s must be a finite number > 0 (seconds) (got " +
                 std::to_string(trial.time_s) + ")"};
  if (trial.number < 1) return Error{describe(trial) + ": the trial number must be >= 1"};
  for (std::size_t e = 0; e < kErrorTypes.size(); ++e)
    if (trial.errors[e] < 0)
      return Error{describe(trial) + ": " + std::string(key(kErrorTypes[e])) +
                   " must be an integer >= 0 (got " + std::to_string(trial.errors[e]) + ")"};
  return {};
}

Expected<void> check_questionnaire(const Questionnaire& q) {
  for (std::size_t item = 0; item < kTlxItems.size(); ++item) {
    const double score = q.scores[item];
    if (!(std::isfinite(score) && score >= 1.0 && score <= 10.0))
      return Error{"questionnaire of participant '" + q.participant + "' " +
                   std::string(key(q.platform)) + ": " + std::string(key(kTlxItems[item])) +
                   " must be a finite number in [1, 10] (got " + std::to_string(score) + ")"};
  }
  return {};
}

// The writes behind the public calls, each inside a transaction the caller owns.
class Writer {
 public:
  explicit Writer(Connection& db) : db_(db) {}

  Expected<std::int64_t> participant_id(std::int64_t study, const std::string& code) {
    auto statement = db_.prepare("SELECT id FROM participants WHERE study = ?1 AND code = ?2");
    if (!statement) return statement.error();
    statement.value().bind(1, study).bind(2, code);
    auto row = statement.value().step();
    if (!row) return row.error();
    if (!*row) return std::int64_t{0};
    return statement.value().column_int64(0);
  }

  Expected<void> add_participant(std::int64_t study, const Participant& participant) {
    if (!valid_code(participant.code))
      return Error{"participant code '" + participant.code + "' must match [A-Za-z0-9_-]{1,32}"};
    auto existing = db_.prepare("SELECT grp FROM participants WHERE study = ?1 AND code = ?2");
    if (!existing) return existing.error();
    existing.value().bind(1, study).bind(2, participant.code);
    auto row = existing.value().step();
    if (!row) return row.error();
    if (*row) {
      const std::string group = existing.value().column_text(0);
      if (group != key(participant.group))
        return Error{"participant '" + participant.code + "' is " + group + " in the study, not " +
                     std::string(key(participant.group)) + " (a participant has one group)"};
      return {};
    }
    auto seed = db_.prepare("SELECT seed FROM studies WHERE id = ?1");
    if (!seed) return seed.error();
    seed.value().bind(1, study);
    auto found = seed.value().step();
    if (!found) return found.error();
    if (!*found) return Error{"no study with id " + std::to_string(study)};
    const auto order = randomised_platform_order(
        static_cast<std::uint64_t>(seed.value().column_int64(0)), participant.code);
    auto insert = db_.prepare(
        "INSERT INTO participants(study, code, grp, platform_order) VALUES(?1, ?2, ?3, ?4)");
    if (!insert) return insert.error();
    insert.value().bind(1, study).bind(2, participant.code).bind(3, std::string(key(participant.group)))
        .bind(4, order_text(order));
    return insert.value().run();
  }

  // replace: an existing trial with the same key is overwritten (record_trial);
  // otherwise it refuses the trial (import).
  Expected<void> trial(std::int64_t study, const Trial& trial, bool replace) {
    if (auto ok = check_trial(trial); !ok) return ok;
    auto participant = participant_id(study, trial.participant);
    if (!participant) return participant.error();
    if (*participant == 0)
      return Error{describe(trial) + ": the participant is not in the study (add it first)"};
    std::string sql =
        "INSERT INTO trials(study, participant, platform, official, number, time_s, failed_pickup,"
        " stretch_pegs, stretch_handoff, drop_ring, collision, straw)"
        " VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)";
    if (replace)
      sql += " ON CONFLICT(participant, platform, official, number) DO UPDATE SET"
             " time_s = excluded.time_s, failed_pickup = excluded.failed_pickup,"
             " stretch_pegs = excluded.stretch_pegs, stretch_handoff = excluded.stretch_handoff,"
             " drop_ring = excluded.drop_ring, collision = excluded.collision,"
             " straw = excluded.straw, recorded_at = excluded.recorded_at";
    auto insert = db_.prepare(sql);
    if (!insert) return insert.error();
    Statement& s = insert.value();
    s.bind(1, study).bind(2, *participant).bind(3, std::string(key(trial.platform)))
        .bind(4, std::int64_t{trial.official ? 1 : 0}).bind(5, std::int64_t{trial.number})
        .bind(6, trial.time_s);
    for (std::size_t e = 0; e < kErrorTypes.size(); ++e)
      s.bind(static_cast<int>(7 + e), std::int64_t{trial.errors[e]});
    if (auto ok = s.run(); !ok) {
      if (db_.last_was_constraint())
        return Error{describe(trial) + ": already in the study (" + ok.error().message + ")"};
      return ok;
    }
    return {};
  }

  Expected<void> questionnaire(std::int64_t study, const Questionnaire& q, bool replace) {
    if (auto ok = check_questionnaire(q); !ok) return ok;
    auto participant = participant_id(study, q.participant);
    if (!participant) return participant.error();
    if (*participant == 0)
      return Error{"questionnaire of participant '" + q.participant + "' " +
                   std::string(key(q.platform)) + ": the participant is not in the study"};
    std::string sql =
        "INSERT INTO questionnaires(study, participant, platform, mental, physical, accuracy,"
        " feedback, overall) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)";
    if (replace)
      sql += " ON CONFLICT(participant, platform) DO UPDATE SET mental = excluded.mental,"
             " physical = excluded.physical, accuracy = excluded.accuracy,"
             " feedback = excluded.feedback, overall = excluded.overall,"
             " recorded_at = excluded.recorded_at";
    auto insert = db_.prepare(sql);
    if (!insert) return insert.error();
    Statement& s = insert.value();
    s.bind(1, study).bind(2, *participant).bind(3, std::string(key(q.platform)));
    for (std::size_t item = 0; item < kTlxItems.size(); ++item)
      s.bind(static_cast<int>(4 + item), q.scores[item]);
    if (auto ok = s.run(); !ok) {
      if (db_.last_was_constraint())
        return Error{"questionnaire of participant '" + q.participant + "' " +
                     std::string(key(q.platform)) + ": already in the study (" +
                     ok.error().message + ")"};
      return ok;
    }
    return {};
  }

 private:
  Connection& db_;
};

}  // namespace

StudyDatabase::StudyDatabase(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StudyDatabase::StudyDatabase(StudyDatabase&&) noexcept = default;
StudyDatabase& StudyDatabase::operator=(StudyDatabase&&) noexcept = default;
StudyDatabase::~StudyDatabase() = default;

Expected<StudyDatabase> StudyDatabase::open(const std::filesystem::path& file) {
  auto db = Connection::open(file);
  if (!db) return db.error();
  auto version = sqlite_detail::prepare_schema(db.value(), kSchemaVersion);
  if (!version) return version.error();
  auto impl = std::make_unique<Impl>(Impl{std::move(db).value(), *version});
  return StudyDatabase(std::move(impl));
}

const std::filesystem::path& StudyDatabase::file() const { return impl_->db.file(); }
int StudyDatabase::schema_version() const { return impl_->version; }

Expected<StudyInfo> StudyDatabase::ensure_study(const StudySettings& settings) {
  if (settings.name.empty() || settings.name.size() > 200)
    return Error{impl_->db.where() + ": a study name has 1 to 200 characters"};
  if (settings.training_trials < 0 || settings.official_trials < 1)
    return Error{impl_->db.where() + ": study '" + settings.name +
                 "': training_trials must be >= 0 and official_trials >= 1"};
  auto ok = impl_->db.transaction([&]() -> Expected<void> {
    auto insert = impl_->db.prepare(
        "INSERT INTO studies(name, seed, training_trials, official_trials) VALUES(?1, ?2, ?3, ?4)"
        " ON CONFLICT(name) DO NOTHING");
    if (!insert) return insert.error();
    insert.value().bind(1, settings.name).bind(2, static_cast<std::int64_t>(settings.seed))
        .bind(3, std::int64_t{settings.training_trials}).bind(4, std::int64_t{settings.official_trials});
    return insert.value().run();
  });
  if (!ok) return ok.error();
  auto all = studies();
  if (!all) return all.error();
  for (auto& info : all.value())
    if (info.settings.name == settings.name) return info;
  return Error{impl_->db.where() + ": study '" + settings.name + "' vanished after creation"};
}

Expected<std::vector<StudyInfo>> StudyDatabase::studies() const {
  auto select = impl_->db.prepare(
      "SELECT id, name, seed, training_trials, official_trials FROM studies ORDER BY id");
  if (!select) return select.error();
  std::vector<StudyInfo> out;
  for (;;) {
    auto row = select.value().step();
    if (!row) return row.error();
    if (!*row) break;
    Statement& s = select.value();
    StudyInfo info;
    info.id = s.column_int64(0);
    info.settings.name = s.column_text(1);
    info.settings.seed = static_cast<std::uint64_t>(s.column_int64(2));
    info.settings.training_trials = static_cast<int>(s.column_int64(3));
    info.settings.official_trials = static_cast<int>(s.column_int64(4));
    out.push_back(std::move(info));
  }
  return out;
}

Expected<void> StudyDatabase::add_participant(std::int64_t study, const Participant& participant) {
  Writer writer(impl_->db);
  auto ok = impl_->db.transaction([&] { return writer.add_participant(study, participant); });
  if (!ok) return Error{impl_->db.where() + ": " + ok.error().message};
  return {};
}

Expected<std::vector<Participant>> StudyDatabase::participants(std::int64_t study) const {
  auto data = load(study);
  if (!data) return data.error();
  return std::move(data).value().participants;
}

Expected<std::array<Platform, 3>> StudyDatabase::platform_order(std::int64_t study,
                                                                const std::string& code) const {
  auto select =
      impl_->db.prepare("SELECT platform_order FROM participants WHERE study = ?1 AND code = ?2");
  if (!select) return select.error();
  select.value().bind(1, study).bind(2, code);
  auto row = select.value().step();
  if (!row) return row.error();
  if (!*row) return Error{impl_->db.where() + ": participant '" + code + "' is not in the study"};
  const std::string text = select.value().column_text(0);
  auto order = parse_order(text);
  if (!order)
    return Error{impl_->db.where() + ": participant '" + code + "': platform_order '" + text +
                 "' is not a permutation of Humanoid,dVRK,Manual"};
  return *order;
}

Expected<void> StudyDatabase::record_trial(std::int64_t study, const Trial& trial) {
  Writer writer(impl_->db);
  auto ok = impl_->db.transaction([&] { return writer.trial(study, trial, true); });
  if (!ok) return Error{impl_->db.where() + ": " + ok.error().message};
  return {};
}

Expected<void> StudyDatabase::record_questionnaire(std::int64_t study,
                                                   const Questionnaire& questionnaire) {
  Writer writer(impl_->db);
  auto ok = impl_->db.transaction([&] { return writer.questionnaire(study, questionnaire, true); });
  if (!ok) return Error{impl_->db.where() + ": " + ok.error().message};
  return {};
}

Expected<StudyData> StudyDatabase::load(std::int64_t study) const {
  return sqlite_detail::load_study(impl_->db, study);
}

Expected<void> StudyDatabase::import(std::int64_t study, const StudyData& data) {
  Writer writer(impl_->db);
  auto ok = impl_->db.transaction([&]() -> Expected<void> {
    for (const auto& participant : data.participants)
      if (auto done = writer.add_participant(study, participant); !done) return done;
    for (const auto& trial : data.trials)
      if (auto done = writer.trial(study, trial, false); !done) return done;
    for (const auto& questionnaire : data.questionnaires)
      if (auto done = writer.questionnaire(study, questionnaire, false); !done) return done;
    return {};
  });
  if (!ok) return Error{impl_->db.where() + ": nothing imported: " + ok.error().message};
  return {};
}

namespace {
// FNV-1a 64 of the code's bytes (docs/study.md).
std::uint64_t code_hash(const std::string& code) {
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  for (unsigned char byte : code) {
    hash ^= byte;
    hash *= 1099511628211ULL;  // FNV-1a 64 prime
  }
  return hash;
}
}  // namespace

std::array<Platform, 3> randomised_platform_order(std::uint64_t seed, const std::string& code) {
  // std::mt19937_64's outputs are fixed by the standard; std::shuffle and the
  // distributions are not, hence this Fisher–Yates on the raw outputs.
  std::mt19937_64 generator(seed ^ code_hash(code));
  std::array<Platform, 3> order = kPlatforms;
  for (std::size_t i = order.size() - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(generator() % (i + 1));
    std::swap(order[i], order[j]);
  }
  return order;
}

}  // namespace lapsurgie::study
