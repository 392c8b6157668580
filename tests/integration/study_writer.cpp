// A trial writer for the kill -9 test (docs/study.md, "The study database and
// its files"): records trials one after another forever and says
// "committed <n>" once record_trial has returned, so that whatever killed it
// knows which trials the database promised to keep. Trial n's values follow
// from n (time_s = n / 8 + 1 s, errors n mod 2..7) for the checker to verify.
//
//   lapsurgie-study-writer DB

#include <algorithm>
#include <cstdio>
#include <string>

#include "lapsurgie/study/study_database.hpp"

namespace study = lapsurgie::study;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lapsurgie-study-writer DB\n");
    return 2;
  }
  auto db = study::StudyDatabase::open(argv[1]);
  if (!db) {
    std::fprintf(stderr, "lapsurgie-study-writer: %s\n", db.error().message.c_str());
    return 1;
  }
  auto info = db.value().ensure_study({});
  if (!info) {
    std::fprintf(stderr, "lapsurgie-study-writer: %s\n", info.error().message.c_str());
    return 1;
  }
  const std::int64_t id = info->id;
  if (auto ok = db.value().add_participant(id, {"W01", study::Group::novice}); !ok) {
    std::fprintf(stderr, "lapsurgie-study-writer: %s\n", ok.error().message.c_str());
    return 1;
  }
  // Continue after the last trial a previous run left.
  auto data = db.value().load(id);
  if (!data) {
    std::fprintf(stderr, "lapsurgie-study-writer: %s\n", data.error().message.c_str());
    return 1;
  }
  int n = 0;
  for (const auto& trial : data->trials) n = std::max(n, trial.number);
  std::printf("resuming after %d\n", n);
  std::fflush(stdout);
  for (;;) {
    ++n;
    study::Trial trial;
    trial.participant = "W01";
    trial.platform = study::Platform::humanoid;
    trial.number = n;
    trial.official = true;
    trial.time_s = n / 8.0 + 1.0;
    for (std::size_t e = 0; e < trial.errors.size(); ++e)
      trial.errors[e] = n % static_cast<int>(e + 2);
    if (auto ok = db.value().record_trial(id, trial); !ok) {
      std::fprintf(stderr, "lapsurgie-study-writer: %s\n", ok.error().message.c_str());
      return 1;
    }
    std::printf("committed %d\n", n);
    std::fflush(stdout);
  }
}
