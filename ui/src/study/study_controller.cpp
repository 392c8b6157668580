#include "lapsurgie/ui/study/study_controller.hpp"

#include <QAction>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QTimer>
#include <QVBoxLayout>

#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/study/study_csv.hpp"
#include "lapsurgie/ui/study/questionnaire_dialog.hpp"
#include "lapsurgie/ui/study/statistics_window.hpp"
#include "lapsurgie/ui/study/study_session.hpp"
#include "lapsurgie/ui/study/trial_panel.hpp"

namespace lapsurgie::ui::study {

namespace {

const QString kDatabaseFilter = QObject::tr("Study databases (*.sqlite *.db);;All files (*)");
const QString kCsvFilter = QObject::tr("CSV files (*.csv);;All files (*)");

Expected<void> write_text(const QString& file, const std::string& text) {
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
      out.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size())) {
    return Error{file.toStdString() + ": not written: " + out.errorString().toStdString()};
  }
  return {};
}

}  // namespace

StudyController::StudyController(QWidget* window)
    : QObject(window), window_(window), session_(new StudySession(this)) {
  setObjectName(QStringLiteral("studyController"));
  menu_ = new QMenu(tr("&Study"), window);
  menu_->setObjectName(QStringLiteral("studyMenu"));
  const struct {
    QString text;
    const char* name;
    void (StudyController::*slot)();
  } actions[] = {
      {tr("&Open study database…"), "studyOpenAction", &StudyController::choose_database},
      {tr("&New participant…"), "studyNewParticipantAction", &StudyController::new_participant},
      {tr("&Run trial…"), "studyRunTrialAction", &StudyController::run_trial},
      {tr("Enter trial by &hand…"), "studyManualTrialAction", &StudyController::enter_trial_by_hand},
      {tr("&Questionnaire…"), "studyQuestionnaireAction", &StudyController::questionnaire},
      {tr("&Statistics…"), "studyStatisticsAction", &StudyController::statistics},
      {tr("&Import CSV…"), "studyImportAction", &StudyController::import_csv},
      {tr("&Export CSV…"), "studyExportAction", &StudyController::export_csv},
  };
  for (const auto& entry : actions) {
    QAction* action = menu_->addAction(entry.text);
    action->setObjectName(QString::fromLatin1(entry.name));
    connect(action, &QAction::triggered, this, entry.slot);
    if (entry.slot == &StudyController::new_participant || entry.slot == &StudyController::statistics) {
      menu_->addSeparator();
    }
  }
}

StudyController::~StudyController() = default;

Expected<void> StudyController::open_database(const std::filesystem::path& file) { return session_->open(file); }

void StudyController::set_task_event_source(devices::TaskEventSource* source) {
  source_ = source;
  if (trial_panel_) trial_panel_->set_task_event_source(source);
}

void StudyController::set_trial_settings(const st::TrialRecorderSettings& settings) { trial_settings_ = settings; }

TrialPanel& StudyController::trial_panel() {
  if (!trial_panel_) {
    trial_window_ = new QDialog(window_);
    trial_window_->setObjectName(QStringLiteral("studyTrialWindow"));
    trial_window_->setWindowTitle(tr("Study trial"));
    auto* layout = new QVBoxLayout(trial_window_);
    trial_panel_ = new TrialPanel(*session_, trial_settings_, trial_window_);
    trial_panel_->set_task_event_source(source_);
    layout->addWidget(trial_panel_);
    // The questionnaire follows a platform's last official trial.
    connect(trial_panel_, &TrialPanel::saved, this, [this](const st::Trial& trial) {
      if (!trial.official || trial.number < session_->settings().official_trials) return;
      QTimer::singleShot(0, this, [this, trial] {
        QuestionnaireDialog dialog(*session_, trial_window_);
        dialog.preset(QString::fromStdString(trial.participant), trial.platform);
        dialog.exec();
      });
    });
  }
  return *trial_panel_;
}

void StudyController::warn(const QString& title, const QString& text) {
  QMessageBox::warning(window_, title, text);
}

bool StudyController::require_database() {
  if (session_->is_open()) return true;
  choose_database();
  return session_->is_open();
}

void StudyController::choose_database() {
  const QString file = QFileDialog::getSaveFileName(window_, tr("Open or create a study database"), QString(),
                                                    kDatabaseFilter, nullptr, QFileDialog::DontConfirmOverwrite);
  if (file.isEmpty()) return;
  if (auto opened = open_database(QFile::encodeName(file).toStdString()); !opened) {
    warn(tr("Study database not opened"), QString::fromStdString(opened.error().message));
  }
}

void StudyController::new_participant() {
  if (!require_database()) return;
  QDialog dialog(window_);
  dialog.setObjectName(QStringLiteral("studyParticipantDialog"));
  dialog.setWindowTitle(tr("New participant"));
  auto* form = new QFormLayout(&dialog);
  auto* code = new QLineEdit(&dialog);
  code->setPlaceholderText(tr("pseudonymous code, e.g. N01 (never a name)"));
  auto* group = new QComboBox(&dialog);
  group->addItem(tr("novice"), static_cast<int>(st::Group::novice));
  group->addItem(tr("surgeon"), static_cast<int>(st::Group::surgeon));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(tr("Code"), code);
  form->addRow(tr("Group"), group);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  const st::Participant participant{code->text().trimmed().toStdString(),
                                    group->currentData().toInt() == 0 ? st::Group::novice : st::Group::surgeon};
  if (auto added = session_->add_participant(participant); !added) {
    warn(tr("Participant not added"), QString::fromStdString(added.error().message));
    return;
  }
  if (auto order = session_->platform_order(participant.code)) {
    QStringList names;
    for (st::Platform p : order.value()) names << platform_name(p);
    QMessageBox::information(window_, tr("Participant added"),
                             tr("%1: platform order %2").arg(code->text(), names.join(QStringLiteral(" → "))));
  }
}

void StudyController::run_trial() {
  if (!require_database()) return;
  trial_panel().show_page(TrialPanel::timed_page);
  trial_window_->show();
  trial_window_->raise();
}

void StudyController::enter_trial_by_hand() {
  if (!require_database()) return;
  trial_panel().show_page(TrialPanel::manual_page);
  trial_window_->show();
  trial_window_->raise();
}

void StudyController::questionnaire() {
  if (!require_database()) return;
  QuestionnaireDialog dialog(*session_, window_);
  dialog.exec();
}

void StudyController::statistics() {
  if (!require_database()) return;
  if (!statistics_window_) {
    statistics_window_ = new StatisticsWindow(session_, window_);
    statistics_window_->setAttribute(Qt::WA_DeleteOnClose);
    statistics_window_->resize(1000, 700);
  }
  statistics_window_->show();
  statistics_window_->raise();
}

void StudyController::import_csv() {
  if (!require_database()) return;
  const QString trials = QFileDialog::getOpenFileName(window_, tr("Import trials CSV"), QString(), kCsvFilter);
  if (trials.isEmpty()) return;
  const QString tlx = QFileDialog::getOpenFileName(window_, tr("Import questionnaires CSV (Cancel: none)"),
                                                   QString(), kCsvFilter);
  st::StudyData data;
  auto text = io::read_text_file(QFile::encodeName(trials).toStdString());
  if (!text) return warn(tr("Nothing imported"), QString::fromStdString(text.error().message));
  auto parsed = st::parse_trials_csv(text.value(), trials.toStdString());
  if (!parsed) return warn(tr("Nothing imported"), QString::fromStdString(parsed.error().message));
  data.participants = parsed->participants;
  data.trials = parsed->trials;
  if (!tlx.isEmpty()) {
    auto tlx_text = io::read_text_file(QFile::encodeName(tlx).toStdString());
    if (!tlx_text) return warn(tr("Nothing imported"), QString::fromStdString(tlx_text.error().message));
    auto answers = st::parse_tlx_csv(tlx_text.value(), tlx.toStdString());
    if (!answers) return warn(tr("Nothing imported"), QString::fromStdString(answers.error().message));
    data.questionnaires = answers.value();
  }
  if (auto imported = session_->import(data); !imported) {
    return warn(tr("Nothing imported"), QString::fromStdString(imported.error().message));
  }
  QMessageBox::information(window_, tr("Imported"),
                           tr("%1 trials and %2 questionnaires")
                               .arg(data.trials.size())
                               .arg(data.questionnaires.size()));
}

void StudyController::export_csv() {
  if (!require_database()) return;
  auto data = session_->load();
  if (!data) return warn(tr("Nothing exported"), QString::fromStdString(data.error().message));
  const QString trials = QFileDialog::getSaveFileName(window_, tr("Export trials CSV"), QStringLiteral("trials.csv"),
                                                      kCsvFilter);
  if (trials.isEmpty()) return;
  if (auto written = write_text(trials, st::write_trials_csv(data.value())); !written) {
    return warn(tr("Not exported"), QString::fromStdString(written.error().message));
  }
  const QString tlx = QFileDialog::getSaveFileName(window_, tr("Export questionnaires CSV"),
                                                   QStringLiteral("questionnaires.csv"), kCsvFilter);
  if (tlx.isEmpty()) return;
  if (auto written = write_text(tlx, st::write_tlx_csv(data.value())); !written) {
    warn(tr("Not exported"), QString::fromStdString(written.error().message));
  }
}

}  // namespace lapsurgie::ui::study
