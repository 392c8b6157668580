#pragma once
// The study's figures as Qt charts (docs/study.md): box plots of the
// novices' per-trial weighted error or time per platform with the surgeons'
// per-platform means as stars, and the questionnaire's means per item and
// platform as bars.

#include <QString>
#include <array>
#include <vector>

#include "lapsurgie/study/study_statistics.hpp"
#include "lapsurgie/study/study_types.hpp"

class QChart;

namespace lapsurgie::ui::study {

enum class Measure { weighted_error, time_s };

/// Quartiles by linear interpolation between order statistics (R's type 7,
/// NumPy's default); whiskers at the minimum and maximum.
struct BoxFigures {
  double minimum = 0, lower_quartile = 0, median = 0, upper_quartile = 0, maximum = 0;
};
[[nodiscard]] BoxFigures box_figures(std::vector<double> values);

/// Official trials' values of one group on one platform.
[[nodiscard]] std::vector<double> trial_values(const lapsurgie::study::StudyData& data,
                                               lapsurgie::study::Group group,
                                               lapsurgie::study::Platform platform, Measure measure);

/// A new chart (the caller owns it).
[[nodiscard]] QChart* make_box_chart(const lapsurgie::study::StudyData& data,
                                     const lapsurgie::study::StudyStatistics& statistics, Measure measure);
[[nodiscard]] QChart* make_tlx_chart(const lapsurgie::study::StudyStatistics& statistics);

}  // namespace lapsurgie::ui::study
