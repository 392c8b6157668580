// The study's CSV files (docs/study.md, "The study database and its files"):
// a header naming exactly the contract's columns in any order, then one row
// per trial or questionnaire. The first bad row refuses the whole file.

#include "lapsurgie/study/study_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <system_error>
#include <tuple>
#include <utility>

namespace lapsurgie::study {
namespace {

constexpr std::array<std::string_view, 12> kTrialColumns{
    "participant", "group",           "platform", "trial",     "official", "time_s",
    "failed_pickup", "stretch_pegs",  "stretch_handoff", "drop", "collision", "straw"};
constexpr std::array<std::string_view, 7> kTlxColumns{"participant", "platform", "mental",
                                                      "physical",    "accuracy", "feedback",
                                                      "overall"};

struct Record {
  int line = 0;  ///< 1-based line the record starts on
  std::vector<std::string> fields;
};

Error at(std::string_view source, int line, const std::string& what) {
  return Error{std::string(source) + ":" + std::to_string(line) + ": " + what};
}

Error bad(std::string_view source, int line, std::string_view column, std::string_view rule,
          std::string_view got) {
  return at(source, line,
            "column '" + std::string(column) + "': " + std::string(rule) + " (got '" +
                std::string(got) + "')");
}

bool blank(char c) { return c == ' ' || c == '\t'; }

// Spaces and tabs around an unquoted field are not part of it (a hand-typed
// "P01, novice" means "novice").
std::string trimmed(std::string field) {
  std::size_t first = 0;
  while (first < field.size() && blank(field[first])) ++first;
  std::size_t last = field.size();
  while (last > first && blank(field[last - 1])) --last;
  return field.substr(first, last - first);
}

// RFC 4180 records: quoted fields with "" for a quote (and line breaks inside
// quotes); CRLF or LF line ends; a leading UTF-8 BOM; blank lines skipped;
// spaces and tabs around a field ignored.
Expected<std::vector<Record>> split_records(std::string_view text, std::string_view source) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<Record> records;
  Record current;
  std::string field;
  int line = 1;
  bool in_quotes = false;
  bool quoted_field = false;  // the field being read began with a quote
  bool record_open = false;   // something was read since the last line end
  current.line = 1;
  auto end_field = [&] {
    current.fields.push_back(quoted_field ? std::move(field) : trimmed(std::move(field)));
    field.clear();
    quoted_field = false;
  };
  auto end_record = [&] {
    if (record_open) {
      end_field();
      const bool only_blanks = current.fields.size() == 1 && current.fields.front().empty();
      if (!only_blanks) records.push_back(std::move(current));
    }
    current = Record{};
    field.clear();
    record_open = false;
    quoted_field = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field.push_back('"');
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        field.push_back(c);
      }
      continue;
    }
    if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    if (c == '\n') {
      end_record();
      ++line;
      current.line = line;
      continue;
    }
    if (!record_open) current.line = line;
    record_open = true;
    if (c == ',') {
      end_field();
    } else if (c == '"') {
      if (!trimmed(field).empty() || quoted_field)
        return at(source, line, "a quote inside an unquoted field (RFC 4180 quotes a whole field)");
      field.clear();
      in_quotes = true;
      quoted_field = true;
    } else if (quoted_field) {
      if (!blank(c))
        return at(source, line, "text after a closing quote (RFC 4180 quotes a whole field)");
    } else {
      field.push_back(c);
    }
  }
  if (in_quotes) return at(source, current.line, "a quoted field is never closed");
  end_record();
  return records;
}

// Maps each contract column to its position in the file's header.
template <std::size_t N>
Expected<std::array<std::size_t, N>> map_header(const std::vector<Record>& records,
                                                const std::array<std::string_view, N>& columns,
                                                std::string_view source) {
  std::string expected_list;
  for (auto name : columns) expected_list += (expected_list.empty() ? "" : ",") + std::string(name);
  if (records.empty())
    return at(source, 1, "header: missing (expected " + expected_list + ")");
  const Record& header = records.front();
  std::array<std::optional<std::size_t>, N> found{};
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    const std::string& name = header.fields[i];
    std::size_t k = 0;
    while (k < N && columns[k] != name) ++k;
    if (k == N)
      return at(source, header.line,
                "header: unknown column '" + name + "' (expected " + expected_list + ")");
    if (found[k])
      return at(source, header.line, "header: column '" + name + "' appears twice");
    found[k] = i;
  }
  std::array<std::size_t, N> positions{};
  for (std::size_t k = 0; k < N; ++k) {
    if (!found[k])
      return at(source, header.line,
                "header: column '" + std::string(columns[k]) + "' missing (expected " +
                    expected_list + ")");
    positions[k] = *found[k];
  }
  return positions;
}

bool valid_code(std::string_view code) {
  if (code.empty() || code.size() > 32) return false;
  for (char c : code) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::optional<int> parse_int(std::string_view text) {
  long long value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc{} || ptr != end) return std::nullopt;
  if (value < 0 || value > 1'000'000'000) return std::nullopt;
  return static_cast<int>(value);
}

std::optional<double> parse_real(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (text.empty() || ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

constexpr std::string_view kCodeRule = "must match [A-Za-z0-9_-]{1,32}";
constexpr std::string_view kPlatformRule = "must be Humanoid, dVRK or Manual";

std::string write_real(double value) {
  std::array<char, 32> buffer{};
  auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  (void)ec;  // 32 characters hold any double's shortest form
  return std::string(buffer.data(), ptr);
}

}  // namespace

Expected<TrialsFile> parse_trials_csv(std::string_view text, std::string_view source) {
  auto records = split_records(text, source);
  if (!records) return records.error();
  auto header = map_header(*records, kTrialColumns, source);
  if (!header) return header.error();
  const auto& pos = *header;

  TrialsFile file;
  std::map<std::string, std::pair<Group, int>> groups;  // code → (group, line first seen)
  std::map<std::tuple<std::string, Platform, bool, int>, int> seen;  // key → line
  for (std::size_t r = 1; r < records->size(); ++r) {
    const Record& row = (*records)[r];
    if (row.fields.size() != kTrialColumns.size())
      return at(source, row.line,
                "the row has " + std::to_string(row.fields.size()) + " fields, the header " +
                    std::to_string(kTrialColumns.size()));
    auto field = [&](std::size_t k) -> const std::string& { return row.fields[pos[k]]; };
    Trial trial;
    trial.participant = field(0);
    if (!valid_code(trial.participant))
      return bad(source, row.line, kTrialColumns[0], kCodeRule, field(0));
    auto group = parse_group(field(1));
    if (!group) return bad(source, row.line, kTrialColumns[1], "must be novice or surgeon", field(1));
    auto platform = parse_platform(field(2));
    if (!platform) return bad(source, row.line, kTrialColumns[2], kPlatformRule, field(2));
    trial.platform = *platform;
    auto number = parse_int(field(3));
    if (!number || *number < 1)
      return bad(source, row.line, kTrialColumns[3], "must be an integer >= 1", field(3));
    trial.number = *number;
    if (field(4) != "0" && field(4) != "1")
      return bad(source, row.line, kTrialColumns[4], "must be 0 or 1", field(4));
    trial.official = field(4) == "1";
    auto time = parse_real(field(5));
    if (!time || !(*time > 0.0))
      return bad(source, row.line, kTrialColumns[5], "must be a finite number > 0 (seconds)",
                 field(5));
    trial.time_s = *time;
    for (std::size_t e = 0; e < kErrorTypes.size(); ++e) {
      auto count = parse_int(field(6 + e));
      if (!count)
        return bad(source, row.line, kTrialColumns[6 + e], "must be an integer >= 0", field(6 + e));
      trial.errors[e] = *count;
    }
    auto [known, inserted] = groups.try_emplace(trial.participant, *group, row.line);
    if (inserted) {
      file.participants.push_back(Participant{trial.participant, *group});
    } else if (known->second.first != *group) {
      return bad(source, row.line, kTrialColumns[1],
                 "participant '" + trial.participant + "' is " +
                     std::string(key(known->second.first)) + " on line " +
                     std::to_string(known->second.second) + ", a participant has one group",
                 field(1));
    }
    auto [previous, fresh] = seen.try_emplace(
        std::make_tuple(trial.participant, trial.platform, trial.official, trial.number),
        row.line);
    if (!fresh)
      return bad(source, row.line, kTrialColumns[3],
                 "the same participant, platform, official and trial as line " +
                     std::to_string(previous->second),
                 field(3));
    file.trials.push_back(std::move(trial));
  }
  return file;
}

Expected<std::vector<Questionnaire>> parse_tlx_csv(std::string_view text, std::string_view source) {
  auto records = split_records(text, source);
  if (!records) return records.error();
  auto header = map_header(*records, kTlxColumns, source);
  if (!header) return header.error();
  const auto& pos = *header;

  std::vector<Questionnaire> questionnaires;
  std::map<std::pair<std::string, Platform>, int> seen;  // key → line
  for (std::size_t r = 1; r < records->size(); ++r) {
    const Record& row = (*records)[r];
    if (row.fields.size() != kTlxColumns.size())
      return at(source, row.line,
                "the row has " + std::to_string(row.fields.size()) + " fields, the header " +
                    std::to_string(kTlxColumns.size()));
    auto field = [&](std::size_t k) -> const std::string& { return row.fields[pos[k]]; };
    Questionnaire questionnaire;
    questionnaire.participant = field(0);
    if (!valid_code(questionnaire.participant))
      return bad(source, row.line, kTlxColumns[0], kCodeRule, field(0));
    auto platform = parse_platform(field(1));
    if (!platform) return bad(source, row.line, kTlxColumns[1], kPlatformRule, field(1));
    questionnaire.platform = *platform;
    for (std::size_t item = 0; item < kTlxItems.size(); ++item) {
      auto score = parse_real(field(2 + item));
      if (!score || *score < 1.0 || *score > 10.0)
        return bad(source, row.line, kTlxColumns[2 + item], "must be a finite number in [1, 10]",
                   field(2 + item));
      questionnaire.scores[item] = *score;
    }
    auto [previous, fresh] =
        seen.try_emplace(std::make_pair(questionnaire.participant, questionnaire.platform), row.line);
    if (!fresh)
      return bad(source, row.line, kTlxColumns[1],
                 "the same participant and platform as line " + std::to_string(previous->second),
                 field(1));
    questionnaires.push_back(std::move(questionnaire));
  }
  return questionnaires;
}

std::string write_trials_csv(const StudyData& data) {
  std::map<std::string, Group> groups;
  for (const auto& participant : data.participants) groups.emplace(participant.code, participant.group);
  std::string out;
  for (std::size_t k = 0; k < kTrialColumns.size(); ++k)
    out += (k == 0 ? "" : ",") + std::string(kTrialColumns[k]);
  out += '\n';
  for (const auto& trial : data.trials) {
    auto group = groups.find(trial.participant);
    // A trial without its participant gets an empty group, which reading refuses.
    out += trial.participant + ',' + (group == groups.end() ? "" : std::string(key(group->second))) +
           ',' + std::string(key(trial.platform)) + ',' + std::to_string(trial.number) + ',' +
           (trial.official ? "1" : "0") + ',' + write_real(trial.time_s);
    for (int count : trial.errors) out += ',' + std::to_string(count);
    out += '\n';
  }
  return out;
}

std::string write_tlx_csv(const StudyData& data) {
  std::string out;
  for (std::size_t k = 0; k < kTlxColumns.size(); ++k)
    out += (k == 0 ? "" : ",") + std::string(kTlxColumns[k]);
  out += '\n';
  for (const auto& questionnaire : data.questionnaires) {
    out += questionnaire.participant + ',' + std::string(key(questionnaire.platform));
    for (double score : questionnaire.scores) out += ',' + write_real(score);
    out += '\n';
  }
  return out;
}

}  // namespace lapsurgie::study
