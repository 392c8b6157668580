// The study's statistics (docs/study.md, "Statistics and the report"): only
// official trials count; every SD is the sample SD (n − 1); p-values are
// two-sided paired t-tests on the participants' per-platform means.

#include "lapsurgie/study/study_statistics.hpp"

#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <boost/math/distributions/students_t.hpp>

namespace lapsurgie::study {

MeanSd mean_sd(const std::vector<double>& values) {
  MeanSd result;
  result.n = static_cast<int>(values.size());
  if (values.empty()) return result;
  double sum = 0.0;
  for (const double value : values) sum += value;
  const double mean = sum / static_cast<double>(values.size());
  result.mean = mean;
  if (values.size() < 2) return result;
  // Two passes: the squares of deviations, not of the values, keep precision.
  double squares = 0.0;
  for (const double value : values) squares += (value - mean) * (value - mean);
  result.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
  return result;
}

std::optional<double> paired_t_test_p(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return std::nullopt;
  std::vector<double> differences;
  differences.reserve(a.size());
  bool all_equal = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    differences.push_back(a[i] - b[i]);
    if (differences.back() != differences.front()) all_equal = false;
  }
  // The SD of the differences is 0: no difference at all leaves t undefined
  // (0/0); one and the same non-zero difference makes |t| infinite, p = 0
  // (as scipy.stats.ttest_rel answers).
  if (all_equal) return differences.front() == 0.0 ? std::nullopt : std::optional<double>(0.0);
  const MeanSd d = mean_sd(differences);
  if (!d.mean || !d.sd || !(*d.sd > 0.0) || !std::isfinite(*d.sd)) return std::nullopt;
  const double n = static_cast<double>(differences.size());
  const double t = *d.mean / (*d.sd / std::sqrt(n));
  if (std::isnan(t)) return std::nullopt;  // a non-finite input
  const boost::math::students_t distribution(n - 1.0);
  const double p = 2.0 * boost::math::cdf(boost::math::complement(distribution, std::fabs(t)));
  return p > 1.0 ? 1.0 : p;
}

namespace {

// One participant's official trials on one platform.
struct ParticipantSums {
  double error = 0.0;
  double time_s = 0.0;
  int trials = 0;
};

struct GroupPlatformData {
  std::vector<double> errors;
  std::vector<double> times;
  std::map<std::string, ParticipantSums> by_participant;  // sorted by code
};

// The p-value between two platforms' participant means, pairing the codes
// that have both (in code order).
std::optional<double> paired_p(const std::map<std::string, ParticipantSums>& left,
                               const std::map<std::string, ParticipantSums>& right,
                               bool time) {
  std::vector<double> a;
  std::vector<double> b;
  for (const auto& [code, sums] : left) {
    const auto other = right.find(code);
    if (other == right.end()) continue;
    const auto mean = [time](const ParticipantSums& s) {
      return (time ? s.time_s : s.error) / static_cast<double>(s.trials);
    };
    a.push_back(mean(sums));
    b.push_back(mean(other->second));
  }
  return paired_t_test_p(a, b);
}

}  // namespace

StudyStatistics compute_statistics(const StudyData& data) {
  std::map<std::string, Group> group_of;
  for (const Participant& participant : data.participants) {
    group_of.emplace(participant.code, participant.group);
  }

  std::map<Group, std::map<Platform, GroupPlatformData>> collected;
  std::map<Platform, std::array<std::vector<double>, 6>> counts;
  for (const Trial& trial : data.trials) {
    if (!trial.official) continue;
    const auto group = group_of.find(trial.participant);
    if (group == group_of.end()) continue;  // no group: not a study participant
    const double error = weighted_error(trial.errors);
    GroupPlatformData& cell = collected[group->second][trial.platform];
    cell.errors.push_back(error);
    cell.times.push_back(trial.time_s);
    ParticipantSums& sums = cell.by_participant[trial.participant];
    sums.error += error;
    sums.time_s += trial.time_s;
    ++sums.trials;
    auto& per_type = counts[trial.platform];
    for (const ErrorType type : kErrorTypes) {
      per_type[index_of(type)].push_back(static_cast<double>(trial.errors[index_of(type)]));
    }
  }

  StudyStatistics statistics;
  for (const auto& [group, platforms] : collected) {
    for (const auto& [platform, cell] : platforms) {
      PlatformSummary& summary = statistics.groups[group][platform];
      summary.trials = static_cast<int>(cell.errors.size());
      summary.participants = static_cast<int>(cell.by_participant.size());
      summary.error = mean_sd(cell.errors);
      summary.time_s = mean_sd(cell.times);
      for (const auto& [other, other_cell] : platforms) {
        if (other == platform) continue;
        summary.p_error[other] = paired_p(cell.by_participant, other_cell.by_participant, false);
        summary.p_time[other] = paired_p(cell.by_participant, other_cell.by_participant, true);
      }
    }
  }
  for (const auto& [platform, per_type] : counts) {
    for (const ErrorType type : kErrorTypes) {
      statistics.error_types[platform][index_of(type)] = mean_sd(per_type[index_of(type)]);
    }
  }

  std::map<Platform, std::array<std::vector<double>, 5>> scores;
  for (const Questionnaire& questionnaire : data.questionnaires) {
    auto& per_item = scores[questionnaire.platform];
    for (const TlxItem item : kTlxItems) {
      per_item[index_of(item)].push_back(questionnaire.scores[index_of(item)]);
    }
  }
  for (const auto& [platform, per_item] : scores) {
    for (const TlxItem item : kTlxItems) {
      statistics.tlx[platform][index_of(item)] = mean_sd(per_item[index_of(item)]);
    }
  }
  return statistics;
}

}  // namespace lapsurgie::study
