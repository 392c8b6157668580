#pragma once
// The study database the console's study view works on (docs/study.md,
// "Study mode in the console"): which file is open, which study in it, and
// what to suggest next (platform in the participant's stored order, training
// before official, the next trial number). Every window of the study view
// shares one and follows changed().

#include <QObject>
#include <QString>
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/study/study_database.hpp"

namespace lapsurgie::ui::study {

namespace st = lapsurgie::study;

/// What the next trial of one participant should be.
struct NextTrial {
  st::Platform platform = st::Platform::humanoid;
  bool official = false;
  int number = 1;
  bool all_done = false;  ///< every platform has all its trials
};

class StudySession : public QObject {
  Q_OBJECT

 public:
  explicit StudySession(QObject* parent = nullptr);
  ~StudySession() override;

  /// Opens (creating if needed) the database and its study "peg-transfer".
  Expected<void> open(const std::filesystem::path& file);
  [[nodiscard]] bool is_open() const { return database_.has_value(); }
  [[nodiscard]] QString file_name() const;
  [[nodiscard]] const st::StudySettings& settings() const { return info_.settings; }

  [[nodiscard]] Expected<st::StudyData> load() const;
  [[nodiscard]] Expected<std::array<st::Platform, 3>> platform_order(const std::string& code) const;
  [[nodiscard]] Expected<NextTrial> next_trial(const std::string& code) const;
  /// The number the next trial of this kind gets (1 + those stored).
  [[nodiscard]] Expected<int> next_number(const std::string& code, st::Platform platform, bool official) const;

  Expected<void> add_participant(const st::Participant& participant);
  Expected<void> record_trial(const st::Trial& trial);
  Expected<void> record_questionnaire(const st::Questionnaire& questionnaire);
  Expected<void> import(const st::StudyData& data);

 signals:
  /// The file, its participants, trials or questionnaires changed.
  void changed();

 private:
  Expected<void> require_open() const;

  std::optional<st::StudyDatabase> database_;
  st::StudyInfo info_;
};

/// The display names, in kPlatforms order.
[[nodiscard]] QString platform_name(st::Platform platform);

}  // namespace lapsurgie::ui::study
