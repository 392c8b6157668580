#include "gui_study.hpp"

#include <QObject>
#include <QString>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "lapsurgie/devices/dds/task_event_reader.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/study/study_controller.hpp"

namespace lapsurgie::app {

namespace {

int nearest_peg(const sim::TrainerBox& box, const Eigen::Vector3d& p) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < box.pegs.size(); ++i) {
    const double d = (box.pegs[i].base_p_foot - p).head<2>().norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

study::TrialRecorderSettings trial_settings_for(const sim::TrainerBox& box) {
  study::TrialRecorderSettings settings;
  settings.rings_to_place = std::max<int>(1, static_cast<int>(box.rings.size()));
  for (const sim::Ring& ring : box.rings) {
    const int start = nearest_peg(box, ring.base_p_center);
    int target = -1;
    double best_dx = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; start >= 0 && i < box.pegs.size(); ++i) {
      if (static_cast<int>(i) == start) continue;
      const double start_x = box.pegs[static_cast<std::size_t>(start)].base_p_foot.x();
      const double dx = std::abs(box.pegs[i].base_p_foot.x() - start_x);
      if (dx < best_dx) {
        best_dx = dx;
        target = static_cast<int>(i);
      }
    }
    settings.target_peg.push_back(target);  // -1: any peg counts
  }
  return settings;
}

GuiStudy::GuiStudy(ui::MainWindow& window, const std::optional<std::string>& study_db,
                   const devices::dds::DdsSettings* dds) {
  controller_ = window.findChild<ui::study::StudyController*>(QStringLiteral("studyController"));
  if (!controller_) return;
  // The demo's simulator runs the shipped trainer box.
  controller_->set_trial_settings(trial_settings_for(sim::shipped_trainer_box()));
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
