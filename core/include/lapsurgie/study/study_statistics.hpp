#pragma once
// The study's statistics as the paper reports them (docs/study.md): per
// group and platform the per-trial weighted error and time over the official
// trials as mean ± sample SD, two-sided paired t-tests on the participants'
// means between platforms, error-type occurrences per platform (Table III)
// and questionnaire means ± SD per platform. Every SD is the sample SD (n − 1).

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::study {

/// Mean and sample SD; sd is nullopt with fewer than two values, both with none.
struct MeanSd {
  std::optional<double> mean;
  std::optional<double> sd;
  int n = 0;
};

[[nodiscard]] MeanSd mean_sd(const std::vector<double>& values);

/// The two-sided p-value of a paired t-test on (a[i], b[i]); nullopt with
/// fewer than two pairs or when every difference is zero (t = 0/0); 0 when
/// every difference is the same non-zero value (|t| infinite), as SciPy.
[[nodiscard]] std::optional<double> paired_t_test_p(const std::vector<double>& a,
                                                    const std::vector<double>& b);

struct PlatformSummary {
  int trials = 0;        ///< official trials counted
  int participants = 0;  ///< participants with at least one official trial
  MeanSd error;          ///< per-trial weighted error
  MeanSd time_s;
  /// By the other platform of the same group with data: paired on the
  /// participants that have both; nullopt where undefined.
  std::map<Platform, std::optional<double>> p_error;
  std::map<Platform, std::optional<double>> p_time;
};

struct StudyStatistics {
  /// Only groups and platforms with official trials appear.
  std::map<Group, std::map<Platform, PlatformSummary>> groups;
  /// Per-trial count of each error type over every participant's official trials.
  std::map<Platform, std::array<MeanSd, 6>> error_types;
  /// Per platform and item over every questionnaire for that platform.
  std::map<Platform, std::array<MeanSd, 5>> tlx;
};

[[nodiscard]] StudyStatistics compute_statistics(const StudyData& data);

/// The report in the contract's formats (docs/study.md): json is
/// {"weights", "groups", "error_types", "tlx"}; markdown prints Tables II and
/// III and the questionnaire as the paper lays them out; csv one row per figure.
[[nodiscard]] std::string report_json(const StudyStatistics& statistics);
[[nodiscard]] std::string report_markdown(const StudyStatistics& statistics);
[[nodiscard]] std::string report_csv(const StudyStatistics& statistics);

}  // namespace lapsurgie::study
