#pragma once
// The console's study mode wired to the session (docs/study.md, "Study mode
// in the console"): the Study menu's database opened from --study-db, the
// task's rings and target pegs from the trainer box, and the patient side's
// task events read over DDS and handed to the trial panel at ~20 Hz on the
// GUI thread.

#include <QPointer>
#include <memory>
#include <optional>
#include <string>

#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/task_event_source.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/study/trial_recorder.hpp"

namespace lapsurgie::ui {
class MainWindow;
}
namespace lapsurgie::ui::study {
class StudyController;
}

namespace lapsurgie::app {

class GuiStudy {
 public:
  /// `dds`: the session's settings (null without a session: no task events).
  /// A database that does not open is shown as the window's notice.
  /// `recording`: each trial that runs is recorded (docs/recording.md), into
  /// recordings/ beside the study database; null: trials are not recorded.
  GuiStudy(ui::MainWindow& window, const std::optional<std::string>& study_db, const devices::dds::DdsSettings* dds,
           class SessionRecording* recording = nullptr);
  ~GuiStudy();
  GuiStudy(const GuiStudy&) = delete;
  GuiStudy& operator=(const GuiStudy&) = delete;

 private:
  QPointer<ui::study::StudyController> controller_;
  std::unique_ptr<devices::TaskEventSource> source_;
  bool trial_recording_ = false;  ///< the running recording is a trial's (it stops with it)
};

}  // namespace lapsurgie::app
