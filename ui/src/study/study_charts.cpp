#include "lapsurgie/ui/study/study_charts.hpp"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QBoxPlotSeries>
#include <QBoxSet>
#include <QChart>
#include <QColor>
#include <QScatterSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "lapsurgie/ui/study/study_session.hpp"

namespace lapsurgie::ui::study {

namespace {

double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

QString text_of(std::string_view view) { return QString::fromUtf8(view.data(), static_cast<qsizetype>(view.size())); }

}  // namespace

BoxFigures box_figures(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  return BoxFigures{values.front(), quantile(values, 0.25), quantile(values, 0.5), quantile(values, 0.75),
                    values.back()};
}

std::vector<double> trial_values(const st::StudyData& data, st::Group group, st::Platform platform,
                                 Measure measure) {
  std::vector<double> values;
  for (const st::Trial& trial : data.trials) {
    if (!trial.official || trial.platform != platform) continue;
    const auto who = std::find_if(data.participants.begin(), data.participants.end(),
                                  [&](const st::Participant& p) { return p.code == trial.participant; });
    if (who == data.participants.end() || who->group != group) continue;
    values.push_back(measure == Measure::time_s ? trial.time_s : st::weighted_error(trial.errors));
  }
  return values;
}

QChart* make_box_chart(const st::StudyData& data, const st::StudyStatistics& statistics, Measure measure) {
  auto* chart = new QChart;
  const bool time = measure == Measure::time_s;
  chart->setTitle(time ? QObject::tr("Time per trial (novices; ★ surgeons' mean)")
                       : QObject::tr("Weighted error per trial (novices; ★ surgeons' mean)"));
  auto* boxes = new QBoxPlotSeries;
  boxes->setName(QObject::tr("Novices"));
  auto* stars = new QScatterSeries;
  stars->setName(QObject::tr("Surgeons' mean"));
  stars->setMarkerShape(QScatterSeries::MarkerShapeStar);
  stars->setMarkerSize(24);
  stars->setColor(QColor(0xd0, 0x8c, 0x00));
  QStringList categories;
  double top = 0;
  for (st::Platform platform : st::kPlatforms) {
    const int x = static_cast<int>(categories.size());
    const std::vector<double> novices = trial_values(data, st::Group::novice, platform, measure);
    categories << (novices.empty() ? QObject::tr("%1 (no novice trials)").arg(platform_name(platform))
                                   : platform_name(platform));
    const BoxFigures f = box_figures(novices);
    auto* set = new QBoxSet(f.minimum, f.lower_quartile, f.median, f.upper_quartile, f.maximum,
                            platform_name(platform));
    if (novices.empty()) {  // an invisible box keeps the category's place
      set->setPen(Qt::NoPen);
      set->setBrush(Qt::NoBrush);
    }
    boxes->append(set);
    top = std::max(top, f.maximum);
    const auto group = statistics.groups.find(st::Group::surgeon);
    if (group == statistics.groups.end()) continue;
    const auto summary = group->second.find(platform);
    if (summary == group->second.end()) continue;
    const std::optional<double>& mean = time ? summary->second.time_s.mean : summary->second.error.mean;
    if (!mean) continue;
    stars->append(x, *mean);
    top = std::max(top, *mean);
  }
  chart->addSeries(boxes);
  chart->addSeries(stars);
  auto* x_axis = new QBarCategoryAxis;
  x_axis->append(categories);
  auto* y_axis = new QValueAxis;
  y_axis->setTitleText(time ? QObject::tr("time (s)") : QObject::tr("weighted error"));
  y_axis->setRange(0, top > 0 ? top * 1.1 : 1.0);
  chart->addAxis(x_axis, Qt::AlignBottom);
  chart->addAxis(y_axis, Qt::AlignLeft);
  for (QAbstractSeries* series : {static_cast<QAbstractSeries*>(boxes), static_cast<QAbstractSeries*>(stars)}) {
    series->attachAxis(x_axis);
    series->attachAxis(y_axis);
  }
  return chart;
}

QChart* make_tlx_chart(const st::StudyStatistics& statistics) {
  auto* chart = new QChart;
  chart->setTitle(QObject::tr("Questionnaire: mean per item and platform (1–10)"));
  auto* bars = new QBarSeries;
  for (st::Platform platform : st::kPlatforms) {
    auto* set = new QBarSet(platform_name(platform));
    const auto found = statistics.tlx.find(platform);
    for (st::TlxItem item : st::kTlxItems) {
      const bool known = found != statistics.tlx.end() && found->second[st::index_of(item)].mean;
      *set << (known ? *found->second[st::index_of(item)].mean : 0.0);
    }
    bars->append(set);
  }
  chart->addSeries(bars);
  auto* x_axis = new QBarCategoryAxis;
  for (st::TlxItem item : st::kTlxItems) x_axis->append(text_of(st::label(item)));
  auto* y_axis = new QValueAxis;
  y_axis->setRange(0, 10);
  y_axis->setTitleText(QObject::tr("mean score"));
  chart->addAxis(x_axis, Qt::AlignBottom);
  chart->addAxis(y_axis, Qt::AlignLeft);
  bars->attachAxis(x_axis);
  bars->attachAxis(y_axis);
  return chart;
}

}  // namespace lapsurgie::ui::study
