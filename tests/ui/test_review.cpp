// The review window on the fixture recording (test_review_fixture.hpp):
// scrubbing moves the plots' cursor, the arms' read-out, the HUD and the
// picture to that time; playing at 4× advances; an event's click moves the
// time there; the CSV of a range has its cycles. And the console's Record /
// Open recording controls forwarding to a fake RecordingActions.
#include <QAction>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QSlider>
#include <QTemporaryDir>
#include <QToolBar>
#include <QtTest>
#include <cmath>
#include <map>

#include "gui_test_registry.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/review/recording_controller.hpp"
#include "lapsurgie/ui/review/review_window.hpp"
#include "test_review_fixture.hpp"

namespace {

using namespace lapsurgie::review_test;
using lapsurgie::ui::review::RecordingController;
using lapsurgie::ui::review::RecordingIndicator;
using lapsurgie::ui::review::ReviewWindow;

/// Points of each eye away from the HUD's texts and its warning box.
QRgb left_eye_pixel(const QImage& image) { return image.pixel(300, 150); }
QRgb right_eye_pixel(const QImage& image) { return image.pixel(kEyeWidth + 300, 150); }

class FakeRecordingActions : public lapsurgie::ui::review::RecordingActions {
 public:
  lapsurgie::Expected<std::string> start_recording() override {
    ++starts;
    if (!start_error.empty()) return lapsurgie::Error{start_error};
    indicator.recording = true;
    indicator.directory = "/data/rec-1";
    indicator.stopped_reason.clear();
    return indicator.directory;
  }
  void stop_recording() override {
    ++stops;
    indicator.recording = false;
  }
  [[nodiscard]] RecordingIndicator status() const override { return indicator; }

  int starts = 0, stops = 0;
  std::string start_error;
  RecordingIndicator indicator;
};

}  // namespace

class ReviewTest : public QObject {
  Q_OBJECT

 private slots:
  void scrubbingShowsThatTimesPlotsValuesAndFrame() {
    std::map<std::string, int> opens;
    ReviewWindow window(fixture(), fake_opener(&opens));
    window.resize(1400, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QCOMPARE(window.duration(), 10.0);

    window.setCurrentTime(3.0);
    QCOMPARE(window.currentCycle(), std::optional<std::size_t>(300));
    QCOMPARE(window.cursorTime(Arm::left), 3.0);
    QCOMPARE(window.cursorTime(Arm::right), 3.0);
    const QString left_state = window.armStateText(Arm::left);
    QVERIFY2(left_state.contains(QStringLiteral("ENGAGED")), qPrintable(left_state));
    const QString left_values = window.armValuesText(Arm::left);
    QVERIFY2(left_values.contains(QStringLiteral("θ1 13.2°")), qPrintable(left_values));
    QVERIFY(window.armValuesText(Arm::left).contains(QStringLiteral("θ2 -5.0°")));
    QVERIFY(window.armValuesText(Arm::right).contains(QStringLiteral("limited")));
    // The newest frame ≤ 3 s is frame 11 (2.85 s), in the first file.
    QCOMPARE(window.shownFrame(), std::optional<std::size_t>(11));
    QCOMPARE(left_eye_pixel(window.shownImage()), frame_colour(11));
    QCOMPARE(right_eye_pixel(window.shownImage()), frame_colour(11));
    QVERIFY(!window.hudTexts().join(QLatin1Char('|')).contains(QStringLiteral("FROZEN")));
    auto* time = window.findChild<QLabel*>(QStringLiteral("reviewTime"));
    QVERIFY(time && time->text().startsWith(QStringLiteral("3.000 s")));

    // The scrubber: the second file, the HUD's θ warning near the limit, the fault.
    auto* slider = window.findChild<QSlider*>(QStringLiteral("reviewTimeline"));
    QVERIFY(slider);
    slider->setValue(6500);
    QCOMPARE(window.currentTime(), 6.5);
    QCOMPARE(window.cursorTime(Arm::left), 6.5);
    QCOMPARE(window.shownFrame(), std::optional<std::size_t>(25));
    QCOMPARE(left_eye_pixel(window.shownImage()), frame_colour(25));
    QCOMPARE(opens["video_0.mkv"], 1);
    QCOMPARE(opens["video_1.mkv"], 1);
    const QString hud = window.hudTexts().join(QLatin1Char('|'));
    QVERIFY2(hud.contains(QStringLiteral("R  FAULT")), qPrintable(hud));
    QVERIFY2(hud.contains(QStringLiteral("FAULT: right: right master sample")), qPrintable(hud));
    QVERIFY(window.armStateText(Arm::right).contains(QStringLiteral("FAULT")));

    slider->setValue(9500);  // 41.8°: near the 45° limit (warning band 40°); the last frame 2.15 s old
    const QString late = window.hudTexts().join(QLatin1Char('|'));
    QVERIFY2(late.contains(QStringLiteral("θ1 41.8° near limit")), qPrintable(late));
    QVERIFY2(late.contains(QStringLiteral("FROZEN")), qPrintable(late));
    QCOMPARE(window.shownFrame(), std::optional<std::size_t>(29));
    QCOMPARE(left_eye_pixel(window.shownImage()), frame_colour(29));  // the frozen picture stays
    const QDir artifacts(lapsurgie::gui_test::artifacts_dir());
    QVERIFY(window.grab().save(artifacts.filePath(QStringLiteral("review_window.png"))));

    // A click in a plot moves the time there (the middle of 0 … 10 s).
    auto* chart = window.findChild<QChartView*>(QStringLiteral("review.right"));
    QVERIFY(chart);
    const QRectF plot = chart->chart()->plotArea();
    const QPoint middle = chart->mapFromScene(chart->chart()->mapToScene(plot.center()));
    QTest::mouseClick(chart->viewport(), Qt::LeftButton, {}, middle);
    QVERIFY2(std::abs(window.currentTime() - 5.0) < 0.05, qPrintable(QString::number(window.currentTime())));
    QCOMPARE(window.cursorTime(Arm::left), window.currentTime());

    window.setCurrentTime(0.05);  // before the first frame
    QVERIFY(!window.shownFrame());
    QVERIFY(window.hudTexts().join(QLatin1Char('|')).contains(QStringLiteral("NO VIDEO")));
    QCOMPARE(left_eye_pixel(window.shownImage()), qRgb(0, 0, 0));
    QVERIFY(window.armStateText(Arm::left).contains(QStringLiteral("DISABLED")));
  }

  void aFileThatDoesNotOpenSaysNoVideoAndWhy() {
    dr::Recording recording = fixture();
    for (auto& frame : recording.video_frames) frame.file = "video_7.mkv";
    std::map<std::string, int> opens;
    ReviewWindow window(std::move(recording), fake_opener(&opens));
    window.setCurrentTime(3.0);
    window.setCurrentTime(3.5);
    QCOMPARE(opens["video_7.mkv"], 1);  // not retried for every frame
    const QString hud = window.hudTexts().join(QLatin1Char('|'));
    QVERIFY2(hud.contains(QStringLiteral("NO VIDEO")), qPrintable(hud));
    QVERIFY2(hud.contains(QStringLiteral("no such file")), qPrintable(hud));
  }

  void theHudSaysTheLinkTheFrameRateAndTheLatency() {
    dr::Recording recording = fixture();
    rec::JournalEntry start;
    start.wall_ns = kStart;
    start.kind = rec::JournalKind::session;
    start.name = "session_start";
    start.detail = {{"program", "lapsurgie-console"}, {"arguments", {"--demo", "--insecure"}}};
    recording.journal.insert(recording.journal.begin(), start);
    for (auto& frame : recording.video_frames) {
      frame.stamp_valid = true;
      frame.stamp_capture_ns = frame.wall_ns - 45 * kMs;
    }
    std::map<std::string, int> opens;
    ReviewWindow window(std::move(recording), fake_opener(&opens));
    window.setCurrentTime(3.0);  // frames at 2.1, 2.35, 2.6 and 2.85 s in the last second
    const QString hud = window.hudTexts().join(QLatin1Char('|'));
    QVERIFY2(hud.contains(QStringLiteral("UNSECURED LINK")), qPrintable(hud));
    QVERIFY2(hud.contains(QStringLiteral("4 fps · latency p50 45 / p99 45 ms")), qPrintable(hud));
    QCOMPARE(left_eye_pixel(window.shownImage()), frame_colour(11));
  }

  void playingAtFourTimesAdvances() {
    std::map<std::string, int> opens;
    ReviewWindow window(fixture(), fake_opener(&opens));
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto* speed = window.findChild<QComboBox*>(QStringLiteral("reviewSpeed"));
    QVERIFY(speed);
    QCOMPARE(speed->count(), 5);
    QCOMPARE(speed->itemText(0), QStringLiteral("0.25×"));
    speed->setCurrentIndex(4);
    QCOMPARE(window.speed(), 4.0);
    window.setCurrentTime(1.0);
    auto* play = window.findChild<QPushButton*>(QStringLiteral("reviewPlay"));
    QVERIFY(play);
    QTest::mouseClick(play, Qt::LeftButton);
    QVERIFY(window.playing());
    QCOMPARE(play->text(), QStringLiteral("Pause"));
    QTRY_VERIFY(window.currentTime() > 1.5);
    QVERIFY(window.cursorTime(Arm::left) > 1.0);
    QTest::mouseClick(play, Qt::LeftButton);
    QVERIFY(!window.playing());
    const double paused = window.currentTime();
    QTest::qWait(100);  // paused: the time stays (not a timing assertion)
    QCOMPARE(window.currentTime(), paused);
    // At the end it stops by itself.
    window.setCurrentTime(9.9);
    window.setPlaying(true);
    QTRY_VERIFY(!window.playing());
    QCOMPARE(window.currentTime(), 10.0);
  }

  void clickingAnEventMovesTheTimeThere() {
    std::map<std::string, int> opens;
    ReviewWindow window(fixture(), fake_opener(&opens));
    window.resize(1400, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto* list = window.findChild<QListWidget*>(QStringLiteral("reviewEvents"));
    QVERIFY(list);
    QCOMPARE(list->count(), 3);
    QVERIFY2(list->item(0)->text().startsWith(QStringLiteral("2.500 s")), qPrintable(list->item(0)->text()));
    QVERIFY(list->item(1)->text().contains(QStringLiteral("master_stale")));
    QVERIFY(list->item(2)->text().contains(QStringLiteral("grasp")));
    QVERIFY(!window.currentEvent());  // at 0 s: none yet
    for (int row = 0; row < list->count(); ++row) QVERIFY(!list->item(row)->font().bold());

    QListWidgetItem* fault = list->item(1);
    list->scrollToItem(fault);
    QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, list->visualItemRect(fault).center());
    QCOMPARE(window.currentTime(), 6.0);
    QCOMPARE(window.currentEvent(), std::optional<std::size_t>(1));
    QVERIFY(list->item(1)->font().bold());  // the current one is highlighted

    window.setCurrentTime(3.0);  // the current one follows the time
    QCOMPARE(window.currentEvent(), std::optional<std::size_t>(0));
    QVERIFY(list->item(0)->font().bold());
    QVERIFY(!list->item(1)->font().bold());
    window.setCurrentTime(8.0);
    QCOMPARE(window.currentEvent(), std::optional<std::size_t>(2));
    QVERIFY(list->item(2)->font().bold());
    QCOMPARE(list->currentRow(), 2);
  }

  void exportsTheRangeAsCsvAndThePlotsAsPng() {
    std::map<std::string, int> opens;
    ReviewWindow window(fixture(), fake_opener(&opens));
    window.resize(1400, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.setRange(2.0, 2.5);
    QCOMPARE(window.range(), std::make_pair(2.0, 2.5));
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    QString error;
    const QString csv = dir.filePath(QStringLiteral("range.csv"));
    QVERIFY2(window.exportCsv(csv, &error), qPrintable(error));
    QFile file(csv);
    QVERIFY(file.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 1 + 51);  // header, cycles 200 … 250
    QCOMPARE(lines[0], QStringLiteral("t_s,left_state,left_theta1_deg,left_theta2_deg,left_insertion_mm,left_jaw_deg,"
                                      "left_ik_status,left_published,right_state,right_theta1_deg,right_theta2_deg,"
                                      "right_insertion_mm,right_jaw_deg,right_ik_status,right_published"));
    QCOMPARE(lines[1], QStringLiteral("2.000000,engaged,8.8000,-5.0000,102.0000,30.0000,ok,1,"
                                      "engaged,0.0000,10.0000,120.0000,0.0000,limited,1"));
    QVERIFY(lines.last().startsWith(QStringLiteral("2.500000,")));
    file.close();
    // A clutched left arm published nothing: its angles are empty, not zeros.
    window.setRange(4.5, 4.5);
    QVERIFY(window.exportCsv(csv, &error));
    QVERIFY(file.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList clutched = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(clutched.size(), 2);
    QVERIFY2(clutched[1].startsWith(QStringLiteral("4.500000,clutched,,,,30.0000,,0,")), qPrintable(clutched[1]));

    const QString png = QDir(lapsurgie::gui_test::artifacts_dir()).filePath(QStringLiteral("review_plots.png"));
    window.setRange(0.0, 10.0);
    QVERIFY2(window.exportPng(png, &error), qPrintable(error));
    const QImage image(png);
    QVERIFY(!image.isNull());
    QVERIFY(image.width() > 400 && image.height() > 100);
  }

  void theRecordActionForwardsAndShowsRec() {
    lapsurgie::ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    lapsurgie::ui::MainWindow window(instrument);
    window.show();  // its notice line shows only in a shown window
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    FakeRecordingActions actions;
    QStringList opened;
    auto* controller =
        new RecordingController(window, &actions, [&opened](const QString& directory) { opened << directory; });
    auto* file = window.findChild<QMenu*>(QStringLiteral("fileMenu"));
    QVERIFY(file);
    QVERIFY(file->actions().contains(controller->openAction()));
    QVERIFY(file->actions().contains(controller->recordAction()));
    QVERIFY(controller->toolBar()->actions().contains(controller->recordAction()));
    controller->set_directory_chooser([] { return QStringLiteral("/data/rec-0"); });
    controller->openAction()->trigger();
    QCOMPARE(opened, QStringList{QStringLiteral("/data/rec-0")});

    QCOMPARE(controller->recordAction()->text(), QStringLiteral("Record"));
    QVERIFY(controller->indicator()->isHidden());
    controller->recordAction()->trigger();
    QCOMPARE(actions.starts, 1);
    QVERIFY(controller->recordAction()->isChecked());
    QCOMPARE(controller->recordAction()->text(), QStringLiteral("Stop recording"));
    QVERIFY(!controller->indicator()->isHidden());
    actions.indicator.seconds = 65.4;
    QTRY_COMPARE(controller->indicator()->text(), QStringLiteral("REC 01:05"));  // the 4 Hz poll
    controller->recordAction()->trigger();
    QCOMPARE(actions.stops, 1);
    QVERIFY(!controller->recordAction()->isChecked());
    QVERIFY(controller->indicator()->isHidden());

    // It stops by itself (disk full): the notice says why, once.
    controller->recordAction()->trigger();
    QCOMPARE(actions.starts, 2);
    actions.indicator.recording = false;
    actions.indicator.stopped_reason = "disk full: 180 MB free on /data (limit 256 MB)";
    QTRY_VERIFY(window.notice().contains(QStringLiteral("disk full: 180 MB free")));
    QVERIFY(window.notice().startsWith(QStringLiteral("Recording stopped")));
    QVERIFY(!controller->recordAction()->isChecked());
    QVERIFY(controller->indicator()->isHidden());

    // A start refused: the action stays off and the notice says why.
    actions.start_error = "/data/rec-2: not writable";
    controller->recordAction()->trigger();
    QVERIFY(!controller->recordAction()->isChecked());
    QVERIFY(window.notice().contains(QStringLiteral("not writable")));
  }
};

LAPSURGIE_GUI_TEST(ReviewTest)
#include "test_review.moc"
