// The study's CSV import (core study): byte 0 picks the file, even = trials,
// odd = NASA-TLX questionnaires; the rest is the file. What is accepted
// must read back from its own written form (docs/study.md: exact round trip).
#include "fuzz_common.hpp"
#include "lapsurgie/study/study_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace study = lapsurgie::study;
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 2, in)) return 0;
  const auto text = lapsurgie::fuzz::as_text(in.data, in.size);
  if (in.kind == 0) {
    auto trials = study::parse_trials_csv(text, "fuzz-trials.csv");
    if (!trials) return 0;
    study::StudyData written{trials->participants, trials->trials, {}};
    auto again = study::parse_trials_csv(study::write_trials_csv(written), "round-trip");
    lapsurgie::fuzz::check(again && again->trials.size() == trials->trials.size(),
                           "accepted trials do not read back from their written form");
  } else {
    auto tlx = study::parse_tlx_csv(text, "fuzz-tlx.csv");
    if (!tlx) return 0;
    study::StudyData written{{}, {}, *tlx};
    auto again = study::parse_tlx_csv(study::write_tlx_csv(written), "round-trip");
    lapsurgie::fuzz::check(again && again->size() == tlx->size(),
                           "accepted questionnaires do not read back from their written form");
  }
  return 0;
}
