#include "study_tables.hpp"

#include <QHeaderView>
#include <QStringList>
#include <QTableWidget>

#include "lapsurgie/ui/study/study_session.hpp"

namespace lapsurgie::ui::study {

namespace {

QString text_of(std::string_view view) { return QString::fromUtf8(view.data(), static_cast<qsizetype>(view.size())); }

void set(QTableWidget& table, int row, int column, const QString& text) {
  table.setItem(row, column, new QTableWidgetItem(text));
}

QString p_list(const std::map<st::Platform, std::optional<double>>& ps) {
  QStringList parts;
  for (const auto& [other, p] : ps) parts << QStringLiteral("%1: %2").arg(platform_name(other), p_text(p));
  return parts.isEmpty() ? QStringLiteral("—") : parts.join(QStringLiteral("; "));
}

}  // namespace

QString mean_sd_text(const st::MeanSd& value, int decimals) {
  if (!value.mean) return QStringLiteral("—");
  const QString mean = QString::number(*value.mean, 'f', decimals);
  return value.sd ? QStringLiteral("%1 ± %2").arg(mean, QString::number(*value.sd, 'f', decimals)) : mean;
}

QString p_text(const std::optional<double>& p) { return p ? QString::number(*p, 'g', 3) : QStringLiteral("—"); }

void fill_table_ii(QTableWidget& table, const st::StudyStatistics& statistics) {
  table.clear();
  table.setColumnCount(8);
  table.setHorizontalHeaderLabels({QObject::tr("Group"), QObject::tr("Platform"), QObject::tr("Trials"),
                                   QObject::tr("Participants"), QObject::tr("Weighted error"),
                                   QObject::tr("Time (s)"), QObject::tr("p (error)"), QObject::tr("p (time)")});
  int rows = 0;
  for (const auto& [group, platforms] : statistics.groups) rows += static_cast<int>(platforms.size());
  table.setRowCount(rows);
  int row = 0;
  for (const auto& [group, platforms] : statistics.groups) {
    for (const auto& [platform, summary] : platforms) {
      set(table, row, 0, text_of(st::key(group)));
      set(table, row, 1, platform_name(platform));
      set(table, row, 2, QString::number(summary.trials));
      set(table, row, 3, QString::number(summary.participants));
      set(table, row, 4, mean_sd_text(summary.error));
      set(table, row, 5, mean_sd_text(summary.time_s));
      set(table, row, 6, p_list(summary.p_error));
      set(table, row, 7, p_list(summary.p_time));
      ++row;
    }
  }
  table.resizeColumnsToContents();
}

void fill_table_iii(QTableWidget& table, const st::StudyStatistics& statistics) {
  table.clear();
  table.setRowCount(static_cast<int>(st::kErrorTypes.size()));
  table.setColumnCount(2 + static_cast<int>(statistics.error_types.size()));
  QStringList headers{QObject::tr("Error type"), QObject::tr("Weight")};
  for (const auto& entry : statistics.error_types) headers << platform_name(entry.first);
  table.setHorizontalHeaderLabels(headers);
  for (st::ErrorType type : st::kErrorTypes) {
    const int row = static_cast<int>(st::index_of(type));
    set(table, row, 0, text_of(st::label(type)));
    set(table, row, 1, QString::number(st::weight(type)));
    int column = 2;
    for (const auto& [platform, figures] : statistics.error_types) {
      set(table, row, column++, mean_sd_text(figures[st::index_of(type)]));
    }
  }
  table.resizeColumnsToContents();
}

void fill_tlx_table(QTableWidget& table, const st::StudyStatistics& statistics) {
  table.clear();
  table.setRowCount(static_cast<int>(st::kTlxItems.size()));
  table.setColumnCount(1 + static_cast<int>(statistics.tlx.size()));
  QStringList headers{QObject::tr("Item (1–10)")};
  for (const auto& entry : statistics.tlx) headers << platform_name(entry.first);
  table.setHorizontalHeaderLabels(headers);
  for (st::TlxItem item : st::kTlxItems) {
    const int row = static_cast<int>(st::index_of(item));
    set(table, row, 0, text_of(st::label(item)));
    int column = 1;
    for (const auto& [platform, figures] : statistics.tlx) {
      set(table, row, column++, mean_sd_text(figures[st::index_of(item)]));
    }
  }
  table.resizeColumnsToContents();
}

}  // namespace lapsurgie::ui::study
