#include "lapsurgie/ui/study/statistics_window.hpp"

#include <QChart>
#include <QChartView>
#include <QCoreApplication>
#include <QGraphicsLayout>
#include <QResizeEvent>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "lapsurgie/ui/study/study_charts.hpp"
#include "lapsurgie/ui/study/study_session.hpp"
#include "study_tables.hpp"

namespace lapsurgie::ui::study {

namespace {

const std::array<const char*, 3> kChartFiles{"error_boxplot", "time_boxplot", "questionnaire"};
const QSize kExportSize(1200, 800);

/// A chart in a tab not shown has not been laid out (Qt does that on the
/// event loop when it shows): resize and lay it out now, for an export at once.
void lay_out(QChartView& view) {
  QResizeEvent resize(view.size(), view.size());
  QCoreApplication::sendEvent(&view, &resize);
  if (QGraphicsLayout* layout = view.chart()->layout()) layout->activate();
}

Expected<void> write_png(QChartView& view, const QString& file) {
  QImage image(view.size(), QImage::Format_ARGB32);
  image.fill(Qt::white);
  {
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    view.render(&painter);
  }
  if (!image.save(file, "PNG")) return Error{file.toStdString() + ": PNG not written (check the directory)"};
  return {};
}

Expected<void> write_svg(QChartView& view, const QString& file, const QString& title) {
  QSvgGenerator svg;
  svg.setFileName(file);
  svg.setSize(view.size());
  svg.setViewBox(QRect(QPoint(0, 0), view.size()));
  svg.setTitle(title);
  {
    QPainter painter;
    if (!painter.begin(&svg)) return Error{file.toStdString() + ": SVG not written (check the directory)"};
    view.render(&painter);
  }
  if (QFileInfo(file).size() <= 0) return Error{file.toStdString() + ": SVG came out empty"};
  return {};
}

}  // namespace

StatisticsWindow::StatisticsWindow(StudySession* session, QWidget* parent)
    : QWidget(parent, Qt::Window), session_(session) {
  setObjectName(QStringLiteral("studyStatisticsWindow"));
  setWindowTitle(tr("Study statistics"));
  auto* layout = new QVBoxLayout(this);
  tabs_ = new QTabWidget(this);
  tabs_->setObjectName(QStringLiteral("studyStatisticsTabs"));
  const std::array<QString, 3> table_titles{tr("Table II: error and time"), tr("Table III: error types"),
                                            tr("Questionnaire")};
  for (std::size_t i = 0; i < tables_.size(); ++i) {
    tables_[i] = new QTableWidget(this);
    tables_[i]->setObjectName(QStringLiteral("studyTable%1").arg(i));
    tables_[i]->setEditTriggers(QAbstractItemView::NoEditTriggers);
    tabs_->addTab(tables_[i], table_titles[i]);
  }
  const std::array<QString, 3> chart_titles{tr("Error box plot"), tr("Time box plot"), tr("Questionnaire chart")};
  for (std::size_t i = 0; i < views_.size(); ++i) {
    views_[i] = new QChartView(this);
    views_[i]->setObjectName(QString::fromLatin1(kChartFiles[i]));
    views_[i]->setRenderHint(QPainter::Antialiasing);
    views_[i]->resize(kExportSize);  // the export size until the window lays it out
    tabs_->addTab(views_[i], chart_titles[i]);
  }
  layout->addWidget(tabs_, 1);
  auto* row = new QHBoxLayout;
  auto* reload_button = new QPushButton(tr("Reload"), this);
  reload_button->setObjectName(QStringLiteral("studyStatisticsReload"));
  auto* export_button = new QPushButton(tr("Export charts (PNG, SVG) and figures (CSV)…"), this);
  export_button->setObjectName(QStringLiteral("studyStatisticsExport"));
  connect(reload_button, &QPushButton::clicked, this, &StatisticsWindow::reload);
  connect(export_button, &QPushButton::clicked, this, &StatisticsWindow::choose_export_directory);
  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("studyStatisticsMessage"));
  message_->setWordWrap(true);
  row->addWidget(reload_button);
  row->addWidget(export_button);
  row->addWidget(message_, 1);
  layout->addLayout(row);
  if (session_) {
    connect(session_, &StudySession::changed, this, &StatisticsWindow::reload);
    reload();
  }
}

void StatisticsWindow::reload() {
  if (!session_) return;
  auto study_data = session_->load();
  if (!study_data) {
    message_->setText(QString::fromStdString(study_data.error().message));
    return;
  }
  show_data(study_data.value());
}

void StatisticsWindow::show_data(const st::StudyData& study_data) {
  statistics_ = st::compute_statistics(study_data);
  fill_tables();
  const std::array<QChart*, 3> charts{make_box_chart(study_data, statistics_, Measure::weighted_error),
                                      make_box_chart(study_data, statistics_, Measure::time_s),
                                      make_tlx_chart(statistics_)};
  for (std::size_t i = 0; i < views_.size(); ++i) {
    QChart* old = views_[i]->chart();
    views_[i]->setChart(charts[i]);  // the view owns the new chart
    delete old;
  }
  message_->setText(tr("%1 participants, %2 trials, %3 questionnaires")
                        .arg(study_data.participants.size())
                        .arg(study_data.trials.size())
                        .arg(study_data.questionnaires.size()));
}

void StatisticsWindow::fill_tables() {
  fill_table_ii(*tables_[table_ii], statistics_);
  fill_table_iii(*tables_[table_iii], statistics_);
  fill_tlx_table(*tables_[table_tlx], statistics_);
}

Expected<QStringList> StatisticsWindow::export_to(const QString& directory) {
  if (!QDir().mkpath(directory)) return Error{directory.toStdString() + ": cannot create the directory"};
  const QDir dir(directory);
  QStringList written;
  for (std::size_t i = 0; i < views_.size(); ++i) {
    QChartView& view = *views_[i];
    if (view.width() < 100 || view.height() < 100) view.resize(kExportSize);
    lay_out(view);
    const QString base = dir.filePath(QString::fromLatin1(kChartFiles[i]));
    if (auto png = write_png(view, base + QStringLiteral(".png")); !png) return png.error();
    if (auto svg = write_svg(view, base + QStringLiteral(".svg"), view.chart()->title()); !svg) return svg.error();
    written << base + QStringLiteral(".png") << base + QStringLiteral(".svg");
  }
  const QString csv = dir.filePath(QStringLiteral("figures.csv"));
  QSaveFile file(csv);
  const std::string text = st::report_csv(statistics_);
  if (!file.open(QIODevice::WriteOnly) || file.write(text.data(), static_cast<qint64>(text.size())) < 0 ||
      !file.commit()) {
    return Error{csv.toStdString() + ": not written: " + file.errorString().toStdString()};
  }
  written << csv;
  return written;
}

void StatisticsWindow::choose_export_directory() {
  const QString directory = QFileDialog::getExistingDirectory(this, tr("Export the study's figures to"));
  if (directory.isEmpty()) return;
  auto written = export_to(directory);
  message_->setText(written ? tr("Wrote %1").arg(written.value().join(QStringLiteral(", ")))
                            : tr("Export failed: %1").arg(QString::fromStdString(written.error().message)));
}

}  // namespace lapsurgie::ui::study
