#include "gui_study.hpp"

#include <QObject>
#include <QString>
#include <iostream>

#include "lapsurgie/devices/dds/task_event_reader.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/study/study_controller.hpp"

namespace lapsurgie::app {

GuiStudy::GuiStudy(ui::MainWindow& window, const std::optional<std::string>& study_db,
                   const devices::dds::DdsSettings* dds) {
  controller_ = window.findChild<ui::study::StudyController*>(QStringLiteral("studyController"));
  if (!controller_) return;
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
