#include "gui_study.hpp"

#include <QObject>
#include <QString>
#include <iostream>

#include "lapsurgie/devices/dds/task_event_reader.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/study/study_controller.hpp"
#include "lapsurgie/ui/study/trial_panel.hpp"
#include "gui_recording.hpp"
#include "session_recording.hpp"

namespace lapsurgie::app {

namespace {

/// A directory name from the trial's label: letters, digits, '-' and '_' only.
std::string directory_word(const QString& label) {
  std::string word;
  for (const QChar c : label) word += c.isLetterOrNumber() || c == QLatin1Char('-') ? c.toLatin1() : '_';
  return word.empty() ? std::string("trial") : word;
}

}  // namespace

GuiStudy::GuiStudy(ui::MainWindow& window, const std::optional<std::string>& study_db,
                   const devices::dds::DdsSettings* dds, SessionRecording* recording) {
  controller_ = window.findChild<ui::study::StudyController*>(QStringLiteral("studyController"));
  if (!controller_) return;
  if (recording) {
    const std::filesystem::path parent = study_db ? std::filesystem::absolute(*study_db).parent_path() / "recordings"
                                                  : GuiRecording::recordings_directory();
    QObject::connect(&controller_->trial_panel(), &ui::study::TrialPanel::trialRunningChanged, controller_,
                     [this, recording, parent, &window](bool running, const QString& label) {
                       if (running && !recording->recording()) {
                         auto started = recording->start_recording_in(parent / directory_word(label));
                         trial_recording_ = started.has_value();
                         if (!started) window.show_notice(QString::fromStdString(started.error().message), true);
                       } else if (!running && trial_recording_) {
                         recording->stop_recording("the trial stopped");
                         trial_recording_ = false;
                       }
                     });
  }
  // The demo's simulator runs the shipped trainer box.
  controller_->set_trial_settings(study::trial_settings_for(sim::shipped_trainer_box()));
  if (study_db) {
    if (auto opened = controller_->open_database(*study_db); !opened) {
      std::cerr << "lapsurgie-console: --study-db: " << opened.error().message << "\n";
      window.show_notice(
          QObject::tr("Study database not opened: %1").arg(QString::fromStdString(opened.error().message)), true);
    }
  }
  if (!dds) return;
  auto source = devices::dds::make_task_event_source(*dds);
  if (!source) {
    std::cerr << "lapsurgie-console: study: no task events (" << source.error().message
              << "): trials are timed by the observer's keys\n";
    return;
  }
  source_ = std::move(source).value();
  controller_->set_task_event_source(source_.get());
}

GuiStudy::~GuiStudy() {
  if (controller_) controller_->set_task_event_source(nullptr);  // the panel stops polling before the reader goes
}

}  // namespace lapsurgie::app
