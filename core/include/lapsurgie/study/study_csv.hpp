#pragma once
// The study's CSV files (docs/study.md). Trials:
//   participant,group,platform,trial,official,time_s,failed_pickup,stretch_pegs,
//   stretch_handoff,drop,collision,straw
// Questionnaires:
//   participant,platform,mental,physical,accuracy,feedback,overall
// A file is read whole: the first bad row refuses all of it, with the file,
// the line number, the column and the rule. Writing then reading gives the
// same values exactly (shortest round-trip decimals).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::study {

struct TrialsFile {
  std::vector<Participant> participants;  ///< in first-seen order
  std::vector<Trial> trials;              ///< in file order
};

[[nodiscard]] Expected<TrialsFile> parse_trials_csv(std::string_view text, std::string_view source);
[[nodiscard]] Expected<std::vector<Questionnaire>> parse_tlx_csv(std::string_view text,
                                                                 std::string_view source);

/// The group column comes from data.participants.
[[nodiscard]] std::string write_trials_csv(const StudyData& data);
[[nodiscard]] std::string write_tlx_csv(const StudyData& data);

}  // namespace lapsurgie::study
