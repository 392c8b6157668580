// The console's preferences in QSettings: the head-mounted display's screen,
// side-by-side mode and HUD disparity round-trip; a bad stored value is
// ignored with the preference and the rule, as the other preferences are.
#include <QSettings>
#include <QTemporaryDir>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/ui/preferences.hpp"

using lapsurgie::ui::Preferences;

class PreferencesTest : public QObject {
  Q_OBJECT

 private slots:
  void hmd_preferences_round_trip_through_qsettings() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    QSettings settings(dir.filePath(QStringLiteral("console.ini")), QSettings::IniFormat);
    Preferences written;
    written.hmd_screen = QStringLiteral("HDMI-1");
    written.hmd_sbs_mode = lapsurgie::video::SbsMode::half;
    written.hud_disparity_px = 12;
    written.clutch_key = QKeySequence(Qt::Key_F9);
    written.save(settings);
    settings.sync();
    QCOMPARE(settings.value(QStringLiteral("hmd/screen")).toString(), QStringLiteral("HDMI-1"));
    QCOMPARE(settings.value(QStringLiteral("hmd/sbs_mode")).toString(), QStringLiteral("half"));
    QCOMPARE(settings.value(QStringLiteral("hmd/hud_disparity_px")).toInt(), 12);

    QSettings reopened(dir.filePath(QStringLiteral("console.ini")), QSettings::IniFormat);
    QString warning;
    const Preferences read = Preferences::load(reopened, &warning);
    QVERIFY2(warning.isEmpty(), qPrintable(warning));
    QCOMPARE(read.hmd_screen, QStringLiteral("HDMI-1"));
    QCOMPARE(read.hmd_sbs_mode, lapsurgie::video::SbsMode::half);
    QCOMPARE(read.hud_disparity_px, 12);
    QCOMPARE(read.clutch_key, QKeySequence(Qt::Key_F9));

    // Nothing stored: the defaults (primary screen, full SBS, 8 px), no warning.
    QSettings empty(dir.filePath(QStringLiteral("empty.ini")), QSettings::IniFormat);
    const Preferences defaults = Preferences::load(empty, &warning);
    QVERIFY(warning.isEmpty());
    QVERIFY(defaults.hmd_screen.isEmpty());
    QCOMPARE(defaults.hmd_sbs_mode, lapsurgie::video::SbsMode::full);
    QCOMPARE(defaults.hud_disparity_px, 8);
  }

  void bad_stored_hmd_preferences_are_ignored_with_the_reason_data() {
    QTest::addColumn<QString>("setting");
    QTest::addColumn<QString>("value");
    QTest::addColumn<QString>("reason");
    QTest::newRow("disparity 300") << "hmd/hud_disparity_px" << "300"
                                   << "hmd/hud_disparity_px: must be an integer in 0–200 px (got 300)";
    QTest::newRow("negative disparity") << "hmd/hud_disparity_px" << "-1"
                                        << "hmd/hud_disparity_px: must be an integer in 0–200 px (got -1)";
    QTest::newRow("disparity not a number") << "hmd/hud_disparity_px" << "deep"
                                            << "hmd/hud_disparity_px: must be an integer in 0–200 px (got 'deep')";
    QTest::newRow("unknown mode") << "hmd/sbs_mode" << "quarter"
                                  << "hmd/sbs_mode: must be \"full\" or \"half\" (got \"quarter\")";
  }

  void bad_stored_hmd_preferences_are_ignored_with_the_reason() {
    QFETCH(QString, setting);
    QFETCH(QString, value);
    QFETCH(QString, reason);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    QSettings settings(dir.filePath(QStringLiteral("console.ini")), QSettings::IniFormat);
    settings.setValue(QStringLiteral("hmd/screen"), QStringLiteral("HDMI-1"));
    settings.setValue(setting, value);
    QString warning;
    const Preferences read = Preferences::load(settings, &warning);
    QVERIFY2(warning.contains(reason), qPrintable(warning));
    QVERIFY(warning.contains(QStringLiteral("stored preferences ignored")));
    QVERIFY(read.hmd_screen.isEmpty());  // all defaults, as for the other preferences
    QCOMPARE(read.hud_disparity_px, 8);
    QCOMPARE(read.hmd_sbs_mode, lapsurgie::video::SbsMode::full);

    Preferences bad;
    bad.hud_disparity_px = 201;
    QCOMPARE(bad.validate().value_or(QString()),
             QStringLiteral("hmd/hud_disparity_px: must be an integer in 0–200 px (got 201)"));
  }
};

LAPSURGIE_GUI_TEST(PreferencesTest)
#include "test_preferences.moc"
