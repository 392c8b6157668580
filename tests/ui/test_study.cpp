// The console's study mode on a real study database in a temporary
// directory: a trial driven by task events from a fake source (touch starts
// the timer, keys 1–6 tally, suggestions confirmed or dismissed, the last
// ring placed stops it, Save commits it), a trial typed in by hand, the
// questionnaire, the statistics window's figures and its exports.
#include <QBoxPlotSeries>
#include <QBoxSet>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <deque>

#include "gui_test_registry.hpp"
#include "lapsurgie/devices/task_event_source.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/study/questionnaire_dialog.hpp"
#include "lapsurgie/ui/study/statistics_window.hpp"
#include "lapsurgie/ui/study/study_session.hpp"
#include "lapsurgie/ui/study/trial_panel.hpp"

namespace {

namespace st = lapsurgie::study;
using lapsurgie::sim::TaskEvent;
using lapsurgie::sim::TaskEventKind;
using lapsurgie::ui::study::StatisticsWindow;
using lapsurgie::ui::study::StudySession;
using lapsurgie::ui::study::TrialPanel;

/// Feeds the events a test pushes, as the DDS reader would.
class FakeTaskEvents : public lapsurgie::devices::TaskEventSource {
 public:
  void push(TaskEvent event) { queue_.push_back(std::move(event)); }
  std::vector<TaskEvent> take_task_events() override {
    std::vector<TaskEvent> out(queue_.begin(), queue_.end());
    queue_.clear();
    return out;
  }

 private:
  std::deque<TaskEvent> queue_;
};


TaskEvent error_event(double t, st::ErrorType type) {
  TaskEvent e = make_task_event(t, TaskEventKind::error, 0);
  e.error = type;
  e.detail = "scripted";
  return e;
}

int count_of(const st::ErrorCounts& counts, st::ErrorType type) { return counts[st::index_of(type)]; }

/// A study database in a fresh temporary directory with participant N01.
struct Rig {
  QTemporaryDir dir;
  StudySession session;
  Rig() {
    QVERIFY(dir.isValid());
    auto opened = session.open(QFile::encodeName(dir.filePath(QStringLiteral("study.sqlite"))).toStdString());
    QVERIFY2(opened, opened ? "" : opened.error().message.c_str());
    auto added = session.add_participant({"N01", st::Group::novice});
    QVERIFY2(added, added ? "" : added.error().message.c_str());
  }
};

template <typename T>
T* child(QWidget& parent, const char* name) {
  T* found = parent.findChild<T*>(QString::fromLatin1(name));
  if (!found) qFatal("no child %s", name);
  return found;
}

void choose(QWidget& panel, st::Platform platform, bool official) {
  auto* platforms = child<QComboBox>(panel, "studyPlatform");
  platforms->setCurrentIndex(platforms->findData(static_cast<int>(st::index_of(platform))));
  auto* kind = child<QComboBox>(panel, "studyKind");
  kind->setCurrentIndex(kind->findData(official));
}

}  // namespace

class StudyTest : public QObject {
  Q_OBJECT

 private slots:
  void aSimulatedTrialIsTimedTalliedAndSaved() {
    Rig rig;
    FakeTaskEvents source;
    TrialPanel panel(rig.session, st::TrialRecorderSettings{2, {1, 0}});
    source.push(make_task_event(1.0, TaskEventKind::touch, 0));  // before the panel listened: not its trial
    panel.set_task_event_source(&source);
    panel.show();
    choose(panel, st::Platform::humanoid, true);
    QCOMPARE(child<QTabWidget>(panel, "studyPages")->currentIndex(), int(TrialPanel::timed_page));
    QCOMPARE(panel.timer_text(), QStringLiteral("00:00.0"));

    QVERIFY(source.take_task_events().empty());  // discarded when it listened, not fed
    QCOMPARE(panel.recorder().state(), st::TrialState::idle);
    source.push(make_task_event(3.0, TaskEventKind::touch, 0));
    QTRY_COMPARE(panel.recorder().state(), st::TrialState::running);
    QTRY_VERIFY(panel.timer_text() != QStringLiteral("00:00.0"));  // the timer runs between events

    QTest::keyClick(&panel, Qt::Key_1);
    QTest::keyClick(&panel, Qt::Key_1);
    QTest::keyClick(&panel, Qt::Key_4);
    QTest::keyClick(&panel, Qt::Key_6);
    QTest::keyClick(&panel, Qt::Key_Backspace);  // takes back the straw
    QCOMPARE(count_of(panel.recorder().counts(), st::ErrorType::failed_pickup), 2);
    QCOMPARE(count_of(panel.recorder().counts(), st::ErrorType::drop), 1);
    QCOMPARE(count_of(panel.recorder().counts(), st::ErrorType::straw), 0);
    QCOMPARE(child<QTableWidget>(panel, "studyTallies")->item(0, 3)->text(), QStringLiteral("2"));

    source.push(error_event(4.0, st::ErrorType::collision));
    source.push(error_event(5.0, st::ErrorType::stretch_handoff));
    QTRY_COMPARE(panel.suggestion_count(), 2);
    auto* suggestions = child<QListWidget>(panel, "studySuggestions");
    suggestions->setCurrentRow(0);
    QTest::mouseClick(child<QPushButton>(panel, "studyConfirm"), Qt::LeftButton);
    QCOMPARE(panel.suggestion_count(), 1);
    suggestions->setCurrentRow(0);
    QTest::mouseClick(child<QPushButton>(panel, "studyDismiss"), Qt::LeftButton);
    QCOMPARE(panel.suggestion_count(), 0);
    QCOMPARE(count_of(panel.recorder().counts(), st::ErrorType::collision), 1);
    QCOMPARE(count_of(panel.recorder().counts(), st::ErrorType::stretch_handoff), 0);
    QCOMPARE(panel.recorder().weighted(), 2 * 2 + 5 + 3);

    source.push(make_task_event(7.0, TaskEventKind::placed, 0, 1));
    source.push(make_task_event(12.5, TaskEventKind::placed, 1, 0));
    QTRY_COMPARE(panel.recorder().state(), st::TrialState::finished);
    QCOMPARE(panel.timer_text(), QStringLiteral("00:09.5"));

    QTest::mouseClick(child<QPushButton>(panel, "studySave"), Qt::LeftButton);
    QVERIFY2(panel.message().startsWith(QStringLiteral("Saved")), qPrintable(panel.message()));
    auto data = rig.session.load();
    QVERIFY(data);
    QCOMPARE(data->trials.size(), std::size_t{1});
    const st::Trial& trial = data->trials.front();
    QCOMPARE(trial.participant, std::string("N01"));
    QCOMPARE(trial.platform, st::Platform::humanoid);
    QVERIFY(trial.official);
    QCOMPARE(trial.time_s, 9.5);
    QCOMPARE(trial.errors, (st::ErrorCounts{2, 0, 0, 1, 1, 0}));
    QCOMPARE(panel.recorder().state(), st::TrialState::idle);  // ready for the next one
  }

  void savingAnUnfinishedTrialIsRefusedWithAMessage() {
    Rig rig;
    TrialPanel panel(rig.session, st::TrialRecorderSettings{2, {}});
    choose(panel, st::Platform::humanoid, false);
    QTest::mouseClick(child<QPushButton>(panel, "studySave"), Qt::LeftButton);
    QVERIFY2(panel.message().contains(QStringLiteral("not finished")), qPrintable(panel.message()));
    QVERIFY(rig.session.load()->trials.empty());
  }

  // On the real system the observer times the trial: F9 starts, F10 stops
  // (F5-F7 stay the pedal keys).
  void theObserversKeysStartAndStopATrial() {
    Rig rig;
    TrialPanel panel(rig.session, st::TrialRecorderSettings{2, {}});
    choose(panel, st::Platform::humanoid, false);
    QTest::keyClick(&panel, Qt::Key_F5);
    QCOMPARE(panel.recorder().state(), st::TrialState::idle);
    QTest::keyClick(&panel, Qt::Key_F9);
    QCOMPARE(panel.recorder().state(), st::TrialState::running);
    QVERIFY(!panel.recorder().simulator_timed());
    QTest::keyClick(&panel, Qt::Key_F10);
    QCOMPARE(panel.recorder().state(), st::TrialState::finished);
  }

  void aTrialEnteredByHandIsValidatedAndSaved() {
    Rig rig;
    TrialPanel panel(rig.session, st::TrialRecorderSettings{});
    choose(panel, st::Platform::dvrk, false);
    QCOMPARE(child<QTabWidget>(panel, "studyPages")->currentIndex(), int(TrialPanel::manual_page));
    QTest::mouseClick(child<QPushButton>(panel, "studySave"), Qt::LeftButton);  // time still 0
    QVERIFY2(panel.message().contains(QStringLiteral("time_s")), qPrintable(panel.message()));
    child<QDoubleSpinBox>(panel, "studyManualTime")->setValue(61.25);
    child<QSpinBox>(panel, "studyManualCount1")->setValue(2);
    child<QSpinBox>(panel, "studyManualCount5")->setValue(1);
    QCOMPARE(child<QLabel>(panel, "studyManualWeighted")->text(), QStringLiteral("7"));
    QTest::mouseClick(child<QPushButton>(panel, "studySave"), Qt::LeftButton);
    QVERIFY2(panel.message().startsWith(QStringLiteral("Saved")), qPrintable(panel.message()));
    auto data = rig.session.load();
    QCOMPARE(data->trials.size(), std::size_t{1});
    QCOMPARE(data->trials[0].platform, st::Platform::dvrk);
    QVERIFY(!data->trials[0].official);
    QCOMPARE(data->trials[0].time_s, 61.25);
    QCOMPARE(data->trials[0].errors, (st::ErrorCounts{0, 2, 0, 0, 0, 1}));
    // The next training trial on the dVRK is suggested as number 2.
    choose(panel, st::Platform::dvrk, false);
    QCOMPARE(child<QSpinBox>(panel, "studyNumber")->value(), 2);
  }

  void theQuestionnaireIsSaved() {
    Rig rig;
    lapsurgie::ui::study::QuestionnaireDialog dialog(rig.session);
    dialog.preset(QStringLiteral("N01"), st::Platform::manual);
    const std::array<int, 5> scores{7, 3, 8, 2, 9};
    for (st::TlxItem item : st::kTlxItems) {
      const QString name = QStringLiteral("questionnaire_%1").arg(QString::fromUtf8(st::key(item).data()));
      child<QSpinBox>(dialog, name.toLatin1().constData())->setValue(scores[st::index_of(item)]);
    }
    dialog.save();
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    auto data = rig.session.load();
    QCOMPARE(data->questionnaires.size(), std::size_t{1});
    QCOMPARE(data->questionnaires[0].platform, st::Platform::manual);
    QCOMPARE(data->questionnaires[0].scores, (std::array<double, 5>{7, 3, 8, 2, 9}));
  }

  void statisticsShowTheFiguresAndExport() {
    Rig rig;
    // Novices N01, N02 and surgeon S01 on the humanoid and the dVRK; weighted
    // errors are failed pick-ups × 2, so N01 has 2 and 4, N02 6 and 8.
    st::StudyData data;
    data.participants = {{"N02", st::Group::novice}, {"S01", st::Group::surgeon}};
    auto trial = [](const char* who, st::Platform platform, int number, double time_s, int pickups) {
      return st::Trial{who, platform, number, true, time_s, st::ErrorCounts{pickups, 0, 0, 0, 0, 0}};
    };
    data.trials = {trial("N01", st::Platform::humanoid, 1, 100, 1), trial("N01", st::Platform::humanoid, 2, 90, 2),
                   trial("N02", st::Platform::humanoid, 1, 80, 3), trial("N02", st::Platform::humanoid, 2, 70, 4),
                   trial("N01", st::Platform::dvrk, 1, 50, 0),     trial("N01", st::Platform::dvrk, 2, 40, 1),
                   trial("N02", st::Platform::dvrk, 1, 45, 1),     trial("N02", st::Platform::dvrk, 2, 35, 3),
                   trial("S01", st::Platform::humanoid, 1, 60, 1), trial("S01", st::Platform::humanoid, 2, 40, 0)};
    data.questionnaires = {{"N01", st::Platform::humanoid, {6, 4, 7, 5, 8}},
                           {"N02", st::Platform::humanoid, {8, 6, 5, 7, 6}}};
    data.participants.insert(data.participants.begin(), st::Participant{"N01", st::Group::novice});
    auto imported = rig.session.import(data);
    QVERIFY2(imported, imported ? "" : imported.error().message.c_str());

    StatisticsWindow window(&rig.session);
    window.resize(900, 600);
    window.show();
    QTableWidget* table_ii = window.table(StatisticsWindow::table_ii);
    QCOMPARE(table_ii->rowCount(), 3);  // novices: Humanoid, dVRK; surgeons: Humanoid
    // Novices on the humanoid: errors 2, 4, 6, 8 → 5 ± √(20/3); times 100, 90, 80, 70 → 85 ± 12.91.
    QCOMPARE(table_ii->item(0, 0)->text(), QStringLiteral("novice"));
    QCOMPARE(table_ii->item(0, 1)->text(), QStringLiteral("Humanoid"));
    QCOMPARE(table_ii->item(0, 2)->text(), QStringLiteral("4"));
    QCOMPARE(table_ii->item(0, 4)->text(), QStringLiteral("5.00 ± 2.58"));
    QCOMPARE(table_ii->item(0, 5)->text(), QStringLiteral("85.00 ± 12.91"));
    QTableWidget* table_iii = window.table(StatisticsWindow::table_iii);
    // Failed pick-ups per trial on the humanoid over all six trials: 1,2,3,4,1,0 → 1.83 ± 1.47.
    QCOMPARE(table_iii->item(0, 2)->text(), QStringLiteral("1.83 ± 1.47"));
    QTableWidget* tlx = window.table(StatisticsWindow::table_tlx);
    QCOMPARE(tlx->item(0, 1)->text(), QStringLiteral("7.00 ± 1.41"));  // mental demand: 6, 8

    auto* error_chart = window.chart_view(StatisticsWindow::error_chart)->chart();
    const auto boxes = error_chart->series();
    QCOMPARE(boxes.size(), 2);
    auto* box_series = qobject_cast<QBoxPlotSeries*>(boxes[0]);
    QVERIFY(box_series);
    QCOMPARE(box_series->boxSets()[0]->at(QBoxSet::Median), 5.0);
    QCOMPARE(box_series->boxSets()[0]->at(QBoxSet::LowerQuartile), 3.5);
    auto* stars = qobject_cast<QScatterSeries*>(boxes[1]);
    QVERIFY(stars);
    QCOMPARE(stars->markerShape(), QScatterSeries::MarkerShapeStar);
    QCOMPARE(stars->count(), 1);  // the surgeon has only the humanoid
    QCOMPARE(stars->at(0), QPointF(0, 1.0));  // S01's errors 2, 0

    QTemporaryDir out;
    auto written = window.export_to(out.path());
    QVERIFY2(written, written ? "" : written.error().message.c_str());
    QCOMPARE(written->size(), 7);
    for (const QString& file : written.value()) {
      QVERIFY2(QFileInfo(file).size() > 0, qPrintable(file));
    }
    const QImage png(out.filePath(QStringLiteral("error_boxplot.png")));
    QVERIFY(!png.isNull());
    QCOMPARE(png.size(), window.chart_view(StatisticsWindow::error_chart)->size());
    // Drawn, not blank: the boxes, axes and labels darken a share of the pixels.
    int dark = 0;
    for (int y = 0; y < png.height(); ++y) {
      for (int x = 0; x < png.width(); ++x) dark += qGray(png.pixel(x, y)) < 128 ? 1 : 0;
    }
    QVERIFY2(dark > png.width() * png.height() / 200, qPrintable(QString::number(dark)));
    QFile svg(out.filePath(QStringLiteral("time_boxplot.svg")));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    QVERIFY(svg.readAll().contains("<svg"));
    QFile csv(out.filePath(QStringLiteral("figures.csv")));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QCOMPARE(csv.readAll(), QByteArray::fromStdString(st::report_csv(window.statistics())));
    // A copy for a person to look at.
    QVERIFY(window.export_to(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("study"))));
  }

  void theMainWindowHasTheStudyMenu() {
    lapsurgie::ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    lapsurgie::ui::MainWindow window(instrument);
    auto* menu = window.findChild<QMenu*>(QStringLiteral("studyMenu"));
    QVERIFY(menu);
    QStringList names;
    for (QAction* action : menu->actions()) {
      if (!action->isSeparator()) names << action->objectName();
    }
    QCOMPARE(names, (QStringList{"studyOpenAction", "studyNewParticipantAction", "studyRunTrialAction",
                                 "studyManualTrialAction", "studyQuestionnaireAction", "studyStatisticsAction",
                                 "studyImportAction", "studyExportAction"}));
  }
};

LAPSURGIE_GUI_TEST(StudyTest)
#include "test_study.moc"
