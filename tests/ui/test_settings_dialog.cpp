// The settings dialog: the file loader's rules are its rules (a bad value
// keeps it open, names the key and the rule, marks and focuses the field),
// a valid edit is accepted and everything untouched survives digit for digit.
// The station's preferences (pedal keys, head-mounted display) round-trip
// through QSettings.
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFile>
#include <QGuiApplication>
#include <QKeySequenceEdit>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <nlohmann/json.hpp>

#include "gui_test_registry.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"
#include "lapsurgie/ui/settings_dialog.hpp"

using lapsurgie::ui::Preferences;
using lapsurgie::ui::SettingsDialog;
using nlohmann::json;

namespace {

std::string shipped() { return std::string(lapsurgie::teleop::shipped_config_json()); }

// Types a value the way each widget takes it.
void set_field(SettingsDialog& dialog, const QString& key, const QString& value) {
  QWidget* widget = dialog.field(key);
  QVERIFY2(widget != nullptr, qPrintable(key));
  if (auto* line = qobject_cast<QLineEdit*>(widget)) {
    line->setText(value);
  } else if (auto* spin = qobject_cast<QSpinBox*>(widget)) {
    spin->setValue(value.toInt());
  } else if (auto* keys = qobject_cast<QKeySequenceEdit*>(widget)) {
    keys->setKeySequence(QKeySequence(value));
  } else if (auto* combo = qobject_cast<QComboBox*>(widget)) {
    const int index = combo->findData(value);
    QVERIFY2(index >= 0, qPrintable(QStringLiteral("%1 has no choice '%2'").arg(key, value)));
    combo->setCurrentIndex(index);
  } else {
    QFAIL(qPrintable(QStringLiteral("no setter for %1").arg(key)));
  }
}

void click_ok(SettingsDialog& dialog) {
  auto* buttons = dialog.findChild<QDialogButtonBox*>();
  QVERIFY(buttons != nullptr);
  buttons->button(QDialogButtonBox::Ok)->click();
}

void show_and_activate(SettingsDialog& dialog) {
  dialog.show();
  QVERIFY(QTest::qWaitForWindowExposed(&dialog));
  dialog.activateWindow();
  QVERIFY(QTest::qWaitForWindowActive(&dialog));
}

}  // namespace

class SettingsDialogTest : public QObject {
  Q_OBJECT

 private slots:
  void every_file_key_has_a_field_named_by_its_dotted_key() {
    SettingsDialog dialog(shipped(), QStringLiteral("console-default.json"), {}, Preferences{});
    for (const char* key : {"loop_rate_hz", "scale", "absolute_orientation", "limits.master_staleness_ms",
                            "limits.gripper_max_deg", "grasper.slow_period_s", "arms.left.profile",
                            "arms.right.rcm.z", "dds.domain_id", "dds.master_names.right", "dds.console_namespace",
                            "video.enabled", "video.source", "video.eye_width", "video.eye_height", "video.fps",
                            "video.address", "video.port", "video.left_device", "video.right_device",
                            "video.device", "video.pipeline", "video.stall_timeout_ms", "video.restart_interval_ms",
                            "preferences.warning_band_deg", "preferences.camera_key", "preferences.hmd_screen",
                            "preferences.hmd_sbs_mode", "preferences.hud_disparity_px"}) {
      QWidget* widget = dialog.field(QLatin1String(key));
      QVERIFY2(widget != nullptr, key);
      QCOMPARE(widget->objectName(), QLatin1String(key));
    }
    QCOMPARE(dialog.field(QStringLiteral("base_T_cam")), nullptr);  // read-only
    QCOMPARE(qobject_cast<QLineEdit*>(dialog.field(QStringLiteral("limits.tip_angular_speed_deg_s")))->text(),
             QStringLiteral("171.88733853924697"));
    QVERIFY(dialog.errorText().isEmpty());
    auto* note = dialog.findChild<QLabel*>(QStringLiteral("settingsRestartNote"));
    QVERIFY(note != nullptr);
    QVERIFY(note->text().contains(QStringLiteral("console starts again")));
  }

  void refuses_a_bad_value_with_the_key_and_the_rule_data() {
    QTest::addColumn<QString>("key");
    QTest::addColumn<QString>("value");
    QTest::addColumn<QString>("refused_key");
    QTest::addColumn<QString>("rule");
    QTest::addColumn<QString>("marked");
    QTest::newRow("loop rate too high") << "loop_rate_hz" << "5000" << "loop_rate_hz"
                                        << "must be in [100, 2000] Hz (got 5000)" << "loop_rate_hz";
    QTest::newRow("scale 0.01") << "scale" << "0.01" << "scale" << "must be in [0.05, 1] (got 0.01)" << "scale";
    QTest::newRow("negative staleness") << "limits.master_staleness_ms" << "-5" << "limits.master_staleness_ms"
                                        << "must be in (0, 200] ms (got -5)" << "limits.master_staleness_ms";
    QTest::newRow("jaw rate 0") << "grasper.jaw_rate_deg_s" << "0" << "grasper.jaw_rate_deg_s"
                                << "must be in (0, 3600] deg/s (got 0)" << "grasper.jaw_rate_deg_s";
    QTest::newRow("gripper min above max") << "limits.gripper_min_deg" << "100" << "limits.gripper_max_deg"
                                           << "above gripper_min_deg" << "limits.gripper_max_deg";
    QTest::newRow("domain 300") << "dds.domain_id" << "300" << "dds.domain_id" << "must be in [0, 232] (got 300)"
                                << "dds.domain_id";
    QTest::newRow("prefix without slash") << "dds.topic_prefix" << "lapsurgie" << "dds.topic_prefix"
                                          << "must be a ROS namespace" << "dds.topic_prefix";
    QTest::newRow("equal arm names") << "dds.arm_names.right" << "left" << "dds.arm_names"
                                     << "left and right must differ" << "dds.arm_names.right";
    QTest::newRow("rcm not a number") << "arms.left.rcm.x" << "abc" << "arms.left.rcm.x" << "not a number"
                                      << "arms.left.rcm.x";
    QTest::newRow("port far from the neutral tip") << "arms.left.rcm.z" << "0.5" << "arms.left.neutral_tip"
                                                   << "must be reachable" << "arms.left.rcm.z";
    QTest::newRow("warning band 95") << "preferences.warning_band_deg" << "95" << "preferences.warning_band_deg"
                                     << "degrees (got 95)" << "preferences.warning_band_deg";
    QTest::newRow("video port 0") << "video.port" << "0" << "video.port" << "must be an integer in [1, 65535] (got 0)"
                                  << "video.port";
    QTest::newRow("odd eye width") << "video.eye_width" << "1281" << "video.eye_width"
                                   << "must be an even integer in [64, 4096] (got 1281)" << "video.eye_width";
    QTest::newRow("fps 0") << "video.fps" << "0" << "video.fps" << "must be a number in (0, 240] frames/s (got 0)"
                           << "video.fps";
    QTest::newRow("pipeline without appsink") << "video.pipeline" << "videotestsrc ! fakesink" << "video.pipeline"
                                              << "appsink name=sink" << "video.pipeline";
    QTest::newRow("restart interval 50") << "video.restart_interval_ms" << "50" << "video.restart_interval_ms"
                                         << "must be a number in [100, 60000] ms (got 50)"
                                         << "video.restart_interval_ms";
    QTest::newRow("hud disparity 300") << "preferences.hud_disparity_px" << "300" << "preferences.hud_disparity_px"
                                       << "must be an integer in 0–200 px (got 300)"
                                       << "preferences.hud_disparity_px";
    QTest::newRow("two pedals one key") << "preferences.camera_key" << "F6" << "preferences.camera_key"
                                        << "'F6' is already preferences.clutch_key" << "preferences.camera_key";
  }

  void refuses_a_bad_value_with_the_key_and_the_rule() {
    QFETCH(QString, key);
    QFETCH(QString, value);
    QFETCH(QString, refused_key);
    QFETCH(QString, rule);
    QFETCH(QString, marked);
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    show_and_activate(dialog);
    set_field(dialog, key, value);
    click_ok(dialog);

    QVERIFY(dialog.isVisible());
    QVERIFY(dialog.result() != QDialog::Accepted);
    const QString error = dialog.errorText();
    QVERIFY2(error.contains(QStringLiteral("key '%1'").arg(refused_key)), qPrintable(error));
    QVERIFY2(error.contains(rule), qPrintable(error));
    auto* label = dialog.findChild<QLabel*>(QStringLiteral("settingsError"));
    QVERIFY(label != nullptr);
    QVERIFY(label->isVisible());
    QCOMPARE(label->text(), error);

    QWidget* field = dialog.field(marked);
    QVERIFY(field->property("invalid").toBool());
    auto* tabs = dialog.findChild<QTabWidget*>();
    QVERIFY(tabs->currentWidget()->isAncestorOf(field));
    QTRY_VERIFY(field->hasFocus());
    // Only the refused key's fields are marked.
    QVERIFY(!dialog.field(QStringLiteral("loop_rate_hz"))->property("invalid").toBool() ||
            marked == QLatin1String("loop_rate_hz"));
  }

  void a_corrected_value_clears_the_refusal_and_is_accepted() {
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    show_and_activate(dialog);
    set_field(dialog, QStringLiteral("scale"), QStringLiteral("0.01"));
    click_ok(dialog);
    QVERIFY(!dialog.errorText().isEmpty());
    set_field(dialog, QStringLiteral("scale"), QStringLiteral("0.5"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QVERIFY(dialog.errorText().isEmpty());
    QVERIFY(!dialog.field(QStringLiteral("scale"))->property("invalid").toBool());
    QCOMPARE(dialog.config().scale, 0.5);
  }

  void a_valid_edit_is_accepted_and_untouched_keys_survive() {
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    show_and_activate(dialog);
    set_field(dialog, QStringLiteral("scale"), QStringLiteral("0.3"));
    // Typed as an operator would.
    auto* staleness = qobject_cast<QLineEdit*>(dialog.field(QStringLiteral("limits.master_staleness_ms")));
    staleness->selectAll();
    QTest::keyClicks(staleness, QStringLiteral("30"));
    set_field(dialog, QStringLiteral("preferences.warning_band_deg"), QStringLiteral("35"));
    set_field(dialog, QStringLiteral("preferences.clutch_key"), QStringLiteral("F8"));
    click_ok(dialog);

    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QVERIFY(!dialog.isVisible());
    QVERIFY2(dialog.errorText().isEmpty(), qPrintable(dialog.errorText()));
    const auto reparsed = lapsurgie::teleop::parse_config(dialog.configJson(), "edited", {});
    QVERIFY2(reparsed.has_value(), reparsed ? "" : reparsed.error().message.c_str());
    QCOMPARE(reparsed->scale, 0.3);
    QVERIFY(qFuzzyCompare(reparsed->limits.master_staleness, 0.030));
    QCOMPARE(dialog.config().scale, 0.3);
    QVERIFY(qFuzzyCompare(dialog.config().limits.master_staleness, 0.030));
    QCOMPARE(dialog.preferences().warning_band_deg, 35.0);
    QCOMPARE(dialog.preferences().clutch_key, QKeySequence(Qt::Key_F8));

    // Everything else, calibration included, is the original document.
    json expected = json::parse(shipped());
    expected["scale"] = 0.3;
    expected["limits"]["master_staleness_ms"] = 30;
    const json edited = json::parse(dialog.configJson());
    QVERIFY(edited == expected);
    QVERIFY(edited.at("base_T_cam") == json::parse(shipped()).at("base_T_cam"));
    QVERIFY(edited.at("arms").at("right").at("neutral_tip") ==
            json::parse(shipped()).at("arms").at("right").at("neutral_tip"));
    QVERIFY(edited.at("limits").at("tip_angular_speed_deg_s").get<double>() == 171.88733853924697);
  }

  void absent_optional_keys_stay_absent() {
    json document = json::parse(shipped());
    document.erase("dds");
    SettingsDialog dialog(document.dump(2), QStringLiteral("console.json"), {}, Preferences{});
    QCOMPARE(qobject_cast<QSpinBox*>(dialog.field(QStringLiteral("dds.domain_id")))->value(), 0);
    QCOMPARE(qobject_cast<QLineEdit*>(dialog.field(QStringLiteral("dds.topic_prefix")))->text(),
             QStringLiteral("/lapsurgie"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QVERIFY(json::parse(dialog.configJson()) == document);
  }

  void a_document_the_loader_refuses_is_shown_with_the_reason() {
    json document = json::parse(shipped());
    document["limits"]["tip_speed_m_s"] = 2.0;
    SettingsDialog dialog(document.dump(2), QStringLiteral("broken.json"), {}, Preferences{});
    QVERIFY(dialog.errorText().contains(QStringLiteral("broken.json: key 'limits.tip_speed_m_s'")));
    QVERIFY(dialog.field(QStringLiteral("limits.tip_speed_m_s"))->property("invalid").toBool());
    click_ok(dialog);
    QVERIFY(dialog.result() != QDialog::Accepted);
    set_field(dialog, QStringLiteral("limits.tip_speed_m_s"), QStringLiteral("0.2"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QCOMPARE(dialog.config().limits.tip_speed, 0.2);
  }

  void cancel_keeps_the_document() {
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    set_field(dialog, QStringLiteral("scale"), QStringLiteral("0.9"));
    dialog.findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Cancel)->click();
    QCOMPARE(dialog.result(), int(QDialog::Rejected));
    QCOMPARE(dialog.configJson(), shipped());
    QCOMPARE(dialog.config().scale, 0.2);
  }

  void the_video_source_offers_the_five_kinds() {
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    auto* source = qobject_cast<QComboBox*>(dialog.field(QStringLiteral("video.source")));
    QVERIFY(source != nullptr);
    QStringList words;
    for (int i = 0; i < source->count(); ++i) words << source->itemData(i).toString();
    words.sort();
    QCOMPARE(words, (QStringList{"rtp_h264", "simulator", "test_pattern", "v4l2_pair", "v4l2_side_by_side"}));
    QCOMPARE(source->currentData().toString(), QStringLiteral("simulator"));
  }

  void two_cameras_on_one_device_are_refused_at_the_right_camera() {
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    show_and_activate(dialog);
    set_field(dialog, QStringLiteral("video.source"), QStringLiteral("v4l2_pair"));
    set_field(dialog, QStringLiteral("video.right_device"), QStringLiteral("/dev/video0"));
    click_ok(dialog);
    QVERIFY(dialog.result() != QDialog::Accepted);
    QVERIFY2(dialog.errorText().contains(QStringLiteral("key 'video.right_device': must differ from left_device")),
             qPrintable(dialog.errorText()));
    QWidget* field = dialog.field(QStringLiteral("video.right_device"));
    QVERIFY(field->property("invalid").toBool());
    QVERIFY(!dialog.field(QStringLiteral("video.source"))->property("invalid").toBool());
    QTRY_VERIFY(field->hasFocus());
  }

  void a_video_change_is_saved_and_the_rest_of_the_document_kept() {
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    QCOMPARE(qobject_cast<QLineEdit*>(dialog.field(QStringLiteral("video.fps")))->text(), QStringLiteral("60"));
    set_field(dialog, QStringLiteral("video.fps"), QStringLiteral("30"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QCOMPARE(dialog.config().video.source.fps, 30.0);
    json expected = json::parse(shipped());
    QVERIFY(expected.contains("video"));
    expected["video"]["fps"] = 30;
    QVERIFY(json::parse(dialog.configJson()) == expected);
  }

  // The user's older file has no "video" section: the loader's defaults are
  // shown, nothing is written untouched, and a change writes only its key.
  void a_document_without_video_shows_the_defaults_and_writes_only_changes() {
    json older = json::parse(shipped());
    older.erase("video");
    {
      SettingsDialog dialog(older.dump(2), QStringLiteral("console.json"), {}, Preferences{});
      QCOMPARE(qobject_cast<QComboBox*>(dialog.field(QStringLiteral("video.source")))->currentData().toString(),
               QStringLiteral("simulator"));
      QCOMPARE(qobject_cast<QSpinBox*>(dialog.field(QStringLiteral("video.port")))->value(), 5600);
      QCOMPARE(qobject_cast<QSpinBox*>(dialog.field(QStringLiteral("video.eye_width")))->value(), 1280);
      QCOMPARE(qobject_cast<QLineEdit*>(dialog.field(QStringLiteral("video.stall_timeout_ms")))->text(),
               QStringLiteral("250"));
      QCOMPARE(qobject_cast<QLineEdit*>(dialog.field(QStringLiteral("video.pipeline")))->text(), QString());
      click_ok(dialog);
      QCOMPARE(dialog.result(), int(QDialog::Accepted));
      QVERIFY(json::parse(dialog.configJson()) == older);
    }
    SettingsDialog dialog(older.dump(2), QStringLiteral("console.json"), {}, Preferences{});
    set_field(dialog, QStringLiteral("video.port"), QStringLiteral("5602"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QCOMPARE(dialog.config().video.source.port, 5602);
    json expected = older;
    expected["video"] = json{{"port", 5602}};
    QVERIFY(json::parse(dialog.configJson()) == expected);
  }

  void an_unknown_source_word_is_shown_and_refused_until_chosen() {
    json document = json::parse(shipped());
    document["video"]["source"] = "webcam";
    SettingsDialog dialog(document.dump(2), QStringLiteral("console.json"), {}, Preferences{});
    QVERIFY2(dialog.errorText().contains(QStringLiteral("key 'video.source': must be one of")),
             qPrintable(dialog.errorText()));
    auto* source = qobject_cast<QComboBox*>(dialog.field(QStringLiteral("video.source")));
    QCOMPARE(source->currentData().toString(), QStringLiteral("webcam"));
    QVERIFY(source->property("invalid").toBool());
    click_ok(dialog);
    QVERIFY(dialog.result() != QDialog::Accepted);
    set_field(dialog, QStringLiteral("video.source"), QStringLiteral("test_pattern"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QCOMPARE(dialog.config().video.source.kind, lapsurgie::video::SourceKind::test_pattern);
  }

  void the_hmd_group_lists_the_screens_and_its_choices_reach_the_preferences() {
    Preferences saved;
    saved.hmd_screen = QStringLiteral("HDMI-9");  // the HMD of another day, unplugged now
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, saved);
    auto* screens = qobject_cast<QComboBox*>(dialog.field(QStringLiteral("preferences.hmd_screen")));
    QVERIFY(screens != nullptr);
    QCOMPARE(screens->itemData(0).toString(), QString());
    QCOMPARE(screens->currentText(), QStringLiteral("HDMI-9 (not connected)"));
    QCOMPARE(screens->currentData().toString(), QStringLiteral("HDMI-9"));

    // Every connected screen is listed with its size: the offscreen platform's
    // one is the primary and has no name (so it is the "Primary screen" entry).
    for (QScreen* screen : QGuiApplication::screens()) {
      const QSize pixels = screen->size() * screen->devicePixelRatio();
      const QString size = QStringLiteral("%1×%2").arg(pixels.width()).arg(pixels.height());
      const int index = screen->name().isEmpty() ? 0 : screens->findData(screen->name());
      QVERIFY2(index >= 0, qPrintable(screen->name()));
      QVERIFY2(screens->itemText(index).contains(size), qPrintable(screens->itemText(index)));
      if (!screen->name().isEmpty()) {
        QVERIFY(screens->itemText(index).startsWith(QStringLiteral("%1 — ").arg(screen->name())));
      }
    }
    QScreen* offscreen = QGuiApplication::primaryScreen();
    QVERIFY(offscreen != nullptr);
    const int primary_index = offscreen->name().isEmpty() ? 0 : screens->findData(offscreen->name());
    QVERIFY(screens->itemText(0).startsWith(QStringLiteral("Primary screen (")));

    auto* mode = qobject_cast<QComboBox*>(dialog.field(QStringLiteral("preferences.hmd_sbs_mode")));
    QVERIFY(mode != nullptr);
    QCOMPARE(mode->count(), 2);
    QCOMPARE(mode->currentText(), QStringLiteral("Full side-by-side"));
    auto* explanation = dialog.findChild<QLabel*>(QStringLiteral("explanation.preferences.hmd_sbs_mode"));
    QVERIFY(explanation != nullptr);
    QVERIFY(explanation->text().contains(QStringLiteral("Half:")));
    QCOMPARE(qobject_cast<QSpinBox*>(dialog.field(QStringLiteral("preferences.hud_disparity_px")))->value(), 8);

    screens->setCurrentIndex(primary_index);
    set_field(dialog, QStringLiteral("preferences.hmd_sbs_mode"), QStringLiteral("half"));
    set_field(dialog, QStringLiteral("preferences.hud_disparity_px"), QStringLiteral("14"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QCOMPARE(dialog.preferences().hmd_screen, offscreen->name());
    QCOMPARE(dialog.preferences().hmd_sbs_mode, lapsurgie::video::SbsMode::half);
    QCOMPARE(dialog.preferences().hud_disparity_px, 14);
    QVERIFY(json::parse(dialog.configJson()) == json::parse(shipped()));  // preferences are not the file
  }

  void an_unplugged_hmd_stays_chosen_when_untouched() {
    Preferences saved;
    saved.hmd_screen = QStringLiteral("HDMI-9");
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, saved);
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));
    QCOMPARE(dialog.preferences().hmd_screen, QStringLiteral("HDMI-9"));
    SettingsDialog primary(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    QCOMPARE(qobject_cast<QComboBox*>(primary.field(QStringLiteral("preferences.hmd_screen")))->currentIndex(), 0);
  }

  void save_round_trips_and_refuses_an_unwritable_path() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    SettingsDialog dialog(shipped(), QStringLiteral("console.json"), {}, Preferences{});
    set_field(dialog, QStringLiteral("loop_rate_hz"), QStringLiteral("1000"));
    click_ok(dialog);
    QCOMPARE(dialog.result(), int(QDialog::Accepted));

    const QString path = dir.filePath(QStringLiteral("lapsurgie-console/console.json"));
    const auto saved = lapsurgie::ui::save_user_configuration(path, dialog.configJson());
    QVERIFY2(saved.has_value(), saved ? "" : saved.error().message.c_str());
    const auto loaded = lapsurgie::teleop::load_config(path.toStdString());
    QVERIFY2(loaded.has_value(), loaded ? "" : loaded.error().message.c_str());
    QCOMPARE(loaded->loop_rate, 1000.0);
    QFile file(path);
    QVERIFY(file.open(QIODevice::ReadOnly));
    QCOMPARE(file.readAll().toStdString(), dialog.configJson());

    // A regular file where the directory should be: refused, naming the file.
    QFile blocker(dir.filePath(QStringLiteral("blocker")));
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    const QString unwritable = dir.filePath(QStringLiteral("blocker/console.json"));
    const auto refused = lapsurgie::ui::save_user_configuration(unwritable, dialog.configJson());
    QVERIFY(!refused.has_value());
    const QString message = QString::fromStdString(refused.error().message);
    QVERIFY2(message.contains(unwritable) && message.contains(QStringLiteral("cannot")), qPrintable(message));
  }

  void screenshot() {
    SettingsDialog dialog(shipped(), QStringLiteral("console-default.json"), {}, Preferences{});
    show_and_activate(dialog);
    const QString dir = lapsurgie::gui_test::artifacts_dir();
    QVERIFY(dialog.grab().save(dir + QStringLiteral("/settings_dialog.png")));
    auto* tabs = dialog.findChild<QTabWidget*>();
    for (int i = 0; i < tabs->count(); ++i) {
      if (tabs->tabText(i) != QLatin1String("Video") && tabs->tabText(i) != QLatin1String("Console")) continue;
      tabs->setCurrentIndex(i);
      QVERIFY(dialog.grab().save(dir + QStringLiteral("/settings_dialog_%1.png").arg(tabs->tabText(i).toLower())));
    }
    set_field(dialog, QStringLiteral("limits.master_staleness_ms"), QStringLiteral("300"));
    click_ok(dialog);
    QVERIFY(dialog.grab().save(dir + QStringLiteral("/settings_dialog_refusal.png")));
  }
};

LAPSURGIE_GUI_TEST(SettingsDialogTest)
#include "test_settings_dialog.moc"
