// The study view fed over real Fast DDS, as the console wires it: the
// patient side's TaskEventPublisher on a private loopback domain (219), the
// console's reader from make_task_event_source() handed to the Study menu's
// controller, whose trial panel polls it on the GUI thread.
#include <QTemporaryDir>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/devices/dds/task_event_publisher.hpp"
#include "lapsurgie/devices/dds/task_event_reader.hpp"
#include "lapsurgie/ui/study/study_controller.hpp"
#include "lapsurgie/ui/study/study_session.hpp"
#include "lapsurgie/ui/study/trial_panel.hpp"

namespace {

namespace st = lapsurgie::study;
namespace dds = lapsurgie::devices::dds;
using lapsurgie::sim::TaskEvent;
using lapsurgie::sim::TaskEventKind;


}  // namespace

class StudyDdsTest : public QObject {
  Q_OBJECT

 private slots:
  void taskEventsOverDdsDriveTheTrial() {
    dds::DdsSettings settings;
    settings.domain_id = 219;
    settings.loopback_only = true;
    auto publisher = dds::TaskEventPublisher::create(settings);
    QVERIFY2(publisher, publisher ? "" : publisher.error().message.c_str());
    auto source = dds::make_task_event_source(settings);
    QVERIFY2(source, source ? "" : source.error().message.c_str());

    QTemporaryDir dir;
    QWidget window;
    lapsurgie::ui::study::StudyController controller(&window);
    auto opened = controller.open_database(QFile::encodeName(dir.filePath(QStringLiteral("s.sqlite"))).toStdString());
    QVERIFY2(opened, opened ? "" : opened.error().message.c_str());
    QVERIFY(controller.session().add_participant({"N01", st::Group::novice}));
    controller.set_trial_settings(st::TrialRecorderSettings{1, {1}});
    controller.set_task_event_source(source.value().get());
    lapsurgie::ui::study::TrialPanel& panel = controller.trial_panel();

    QTRY_VERIFY_WITH_TIMEOUT(publisher.value()->statistics().matched_readers >= 1, 20000);
    QVERIFY(publisher.value()->publish(make_task_event(2.0, TaskEventKind::touch, 0)));
    QTRY_COMPARE_WITH_TIMEOUT(panel.recorder().state(), st::TrialState::running, 10000);
    TaskEvent error = make_task_event(3.0, TaskEventKind::error, 0);
    error.error = st::ErrorType::drop;
    QVERIFY(publisher.value()->publish(error));
    QVERIFY(publisher.value()->publish(make_task_event(6.5, TaskEventKind::placed, 0, 1)));
    QTRY_COMPARE_WITH_TIMEOUT(panel.recorder().state(), st::TrialState::finished, 10000);
    QCOMPARE(panel.recorder().elapsed_s(), 4.5);
    QCOMPARE(panel.suggestion_count(), 1);
    controller.set_task_event_source(nullptr);  // before the reader goes
  }
};

LAPSURGIE_GUI_TEST(StudyDdsTest)
#include "test_study_dds.moc"
