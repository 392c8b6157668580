#pragma once
// The study's statistics as the paper reports them (docs/study.md): Table II
// (per group and platform: trials, participants, weighted error and time as
// mean ± SD, paired-t p-values), Table III (error-type occurrences per
// platform), the questionnaire's means ± SD, and the charts; each chart
// exports as PNG and SVG, the figures as CSV.

#include <QStringList>
#include <QWidget>
#include <array>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/study/study_statistics.hpp"

class QChartView;
class QLabel;
class QTabWidget;
class QTableWidget;

namespace lapsurgie::ui::study {

class StudySession;

class StatisticsWindow : public QWidget {
  Q_OBJECT

 public:
  enum Table { table_ii = 0, table_iii = 1, table_tlx = 2 };
  enum Chart { error_chart = 0, time_chart = 1, tlx_chart = 2 };

  /// Follows `session` (may be null: then only show() feeds it).
  explicit StatisticsWindow(StudySession* session, QWidget* parent = nullptr);

  /// Shows the statistics of `data`.
  void show_data(const lapsurgie::study::StudyData& study_data);
  [[nodiscard]] QTableWidget* table(Table which) const { return tables_[static_cast<std::size_t>(which)]; }
  [[nodiscard]] QChartView* chart_view(Chart which) const { return views_[static_cast<std::size_t>(which)]; }
  [[nodiscard]] const lapsurgie::study::StudyStatistics& statistics() const { return statistics_; }

  /// Writes each chart as <name>.png and <name>.svg and the figures as
  /// figures.csv into `directory`; the files written, or why not.
  Expected<QStringList> export_to(const QString& directory);

 public slots:
  void reload();  ///< from the session's database
  void choose_export_directory();

 private:
  void fill_tables();

  StudySession* session_;
  lapsurgie::study::StudyStatistics statistics_;
  QTabWidget* tabs_;
  std::array<QTableWidget*, 3> tables_{};
  std::array<QChartView*, 3> views_{};
  QLabel* message_;
};

}  // namespace lapsurgie::ui::study
