#pragma once
// The study database (docs/study.md): one SQLite file in WAL mode with
// foreign keys on and a versioned schema, holding studies, participants with
// their stored platform order, trials and questionnaires. Every write is its
// own transaction, committed before the call returns, so a kill -9 at any
// moment loses at most what had not been handed to it yet.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::study {

/// The schema version this build writes (PRAGMA user_version).
inline constexpr int kSchemaVersion = 1;

struct StudySettings {
  std::string name = "peg-transfer";
  std::uint64_t seed = 1;        ///< seeds each participant's platform order
  int training_trials = 2;       ///< per platform, ≥ 0
  int official_trials = 8;       ///< per platform, ≥ 1
};

struct StudyInfo {
  std::int64_t id = 0;
  StudySettings settings;
};

class StudyDatabase {
 public:
  /// Opens (creating and migrating as needed) `file`. Refused with the file
  /// and the reason: not a study database, a newer schema than this build's,
  /// a read-only location.
  static Expected<StudyDatabase> open(const std::filesystem::path& file);

  StudyDatabase(StudyDatabase&&) noexcept;
  StudyDatabase& operator=(StudyDatabase&&) noexcept;
  ~StudyDatabase();

  [[nodiscard]] const std::filesystem::path& file() const;
  [[nodiscard]] int schema_version() const;

  /// The study called settings.name, created with these settings if absent
  /// (an existing study keeps its own settings).
  Expected<StudyInfo> ensure_study(const StudySettings& settings);
  [[nodiscard]] Expected<std::vector<StudyInfo>> studies() const;

  /// Adds a participant with a platform order drawn from the study's seed
  /// and the code (the same on every machine), stored with it. Refused when
  /// the code exists with another group, is empty or not [A-Za-z0-9_-]{1,32}.
  Expected<void> add_participant(std::int64_t study, const Participant& participant);
  [[nodiscard]] Expected<std::vector<Participant>> participants(std::int64_t study) const;
  [[nodiscard]] Expected<std::array<Platform, 3>> platform_order(std::int64_t study,
                                                                 const std::string& code) const;

  /// Stores one finished trial (replacing one with the same participant,
  /// platform, official flag and number), committed on return.
  Expected<void> record_trial(std::int64_t study, const Trial& trial);
  /// Stores (or replaces) one questionnaire, committed on return.
  Expected<void> record_questionnaire(std::int64_t study, const Questionnaire& questionnaire);

  /// Everything the study holds, each kind in the order it was first
  /// recorded (so exporting an imported file keeps its row order).
  [[nodiscard]] Expected<StudyData> load(std::int64_t study) const;
  /// Adds all of `data` in one transaction: all of it or, on the first
  /// refusal, nothing.
  Expected<void> import(std::int64_t study, const StudyData& data);

 private:
  struct Impl;
  explicit StudyDatabase(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The platform order for one participant: a permutation of kPlatforms drawn
/// from std::mt19937_64 seeded with `seed` mixed with the code (docs/study.md
/// says exactly how), so it can be checked by hand.
[[nodiscard]] std::array<Platform, 3> randomised_platform_order(std::uint64_t seed,
                                                                const std::string& code);

}  // namespace lapsurgie::study
