#pragma once
// The statistics window's tables, filled from compute_statistics(): the
// paper's Table II, Table III and the questionnaire's means ± SD.

#include <QString>
#include <optional>

#include "lapsurgie/study/study_statistics.hpp"

class QTableWidget;

namespace lapsurgie::ui::study {

/// "12.34 ± 5.67", "12.34" without an SD, "—" without a mean.
[[nodiscard]] QString mean_sd_text(const lapsurgie::study::MeanSd& value, int decimals = 2);
/// Three significant digits, "—" when undefined.
[[nodiscard]] QString p_text(const std::optional<double>& p);

void fill_table_ii(QTableWidget& table, const lapsurgie::study::StudyStatistics& statistics);
void fill_table_iii(QTableWidget& table, const lapsurgie::study::StudyStatistics& statistics);
void fill_tlx_table(QTableWidget& table, const lapsurgie::study::StudyStatistics& statistics);

}  // namespace lapsurgie::ui::study
