#include "lapsurgie/ui/study/study_session.hpp"

#include <algorithm>

namespace lapsurgie::ui::study {

StudySession::StudySession(QObject* parent) : QObject(parent) {}
StudySession::~StudySession() = default;

QString platform_name(st::Platform platform) {
  const std::string_view name = st::key(platform);
  return QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size()));
}

Expected<void> StudySession::open(const std::filesystem::path& file) {
  auto opened = st::StudyDatabase::open(file);
  if (!opened) return opened.error();
  auto info = opened.value().ensure_study(st::StudySettings{});
  if (!info) return info.error();
  database_.emplace(std::move(opened).value());
  info_ = info.value();
  emit changed();
  return {};
}

QString StudySession::file_name() const {
  return database_ ? QString::fromStdString(database_->file().string()) : QString();
}

Expected<void> StudySession::require_open() const {
  if (!database_) return Error{"no study database is open (Study ▸ Open study database…)"};
  return {};
}

Expected<st::StudyData> StudySession::load() const {
  if (auto ok = require_open(); !ok) return ok.error();
  return database_->load(info_.id);
}

Expected<std::array<st::Platform, 3>> StudySession::platform_order(const std::string& code) const {
  if (auto ok = require_open(); !ok) return ok.error();
  return database_->platform_order(info_.id, code);
}

Expected<int> StudySession::next_number(const std::string& code, st::Platform platform, bool official) const {
  auto data = load();
  if (!data) return data.error();
  int highest = 0;
  for (const st::Trial& trial : data->trials) {
    if (trial.participant == code && trial.platform == platform && trial.official == official) {
      highest = std::max(highest, trial.number);
    }
  }
  return highest + 1;
}

Expected<NextTrial> StudySession::next_trial(const std::string& code) const {
  auto order = platform_order(code);
  if (!order) return order.error();
  auto data = load();
  if (!data) return data.error();
  // Platforms in the stored order; on each, the training trials first.
  for (st::Platform platform : order.value()) {
    int training = 0;
    int official = 0;
    for (const st::Trial& trial : data->trials) {
      if (trial.participant != code || trial.platform != platform) continue;
      (trial.official ? official : training) += 1;
    }
    if (training < info_.settings.training_trials) return NextTrial{platform, false, training + 1, false};
    if (official < info_.settings.official_trials) return NextTrial{platform, true, official + 1, false};
  }
  return NextTrial{order.value().back(), true, info_.settings.official_trials, true};
}

Expected<void> StudySession::add_participant(const st::Participant& participant) {
  if (auto ok = require_open(); !ok) return ok;
  auto added = database_->add_participant(info_.id, participant);
  if (added) emit changed();
  return added;
}

Expected<void> StudySession::record_trial(const st::Trial& trial) {
  if (auto ok = require_open(); !ok) return ok;
  auto recorded = database_->record_trial(info_.id, trial);
  if (recorded) emit changed();
  return recorded;
}

Expected<void> StudySession::record_questionnaire(const st::Questionnaire& questionnaire) {
  if (auto ok = require_open(); !ok) return ok;
  auto recorded = database_->record_questionnaire(info_.id, questionnaire);
  if (recorded) emit changed();
  return recorded;
}

Expected<void> StudySession::import(const st::StudyData& data) {
  if (auto ok = require_open(); !ok) return ok;
  auto imported = database_->import(info_.id, data);
  if (imported) emit changed();
  return imported;
}

}  // namespace lapsurgie::ui::study
