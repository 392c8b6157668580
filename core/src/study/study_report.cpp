// The study's report in its three formats (docs/study.md, "Statistics and
// the report"): json for programs, markdown laid out as the paper's Tables
// II and III and the questionnaire table, csv with one row per figure.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "lapsurgie/study/study_statistics.hpp"

namespace lapsurgie::study {

namespace {

using Json = nlohmann::ordered_json;

Json number_or_null(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return nullptr;
  return *value;
}

Json mean_sd_json(const MeanSd& value) {
  return Json{{"mean", number_or_null(value.mean)}, {"sd", number_or_null(value.sd)}};
}

Json p_values_json(const std::map<Platform, std::optional<double>>& p_values) {
  Json out = Json::object();
  for (const auto& [other, p] : p_values) out[std::string(key(other))] = number_or_null(p);
  return out;
}

// ---- markdown ---------------------------------------------------------------

std::string printf_double(const char* format, double value) {
  std::array<char, 64> buffer{};
  const int length = std::snprintf(buffer.data(), buffer.size(), format, value);
  return std::string(buffer.data(), static_cast<std::size_t>(length > 0 ? length : 0));
}

constexpr std::string_view kUndefined = "—";

std::string format_fixed(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return std::string(kUndefined);
  return printf_double("%.2f", *value);
}

// "12.50 ± 3.10": the paper's two decimals.
std::string format_mean_sd(const MeanSd& value) {
  if (!value.mean) return std::string(kUndefined);
  return format_fixed(value.mean) + " ± " + format_fixed(value.sd);
}

// Three significant digits; "< 0.001" below the resolution the paper reports.
std::string format_p(const std::optional<double>& p) {
  if (!p || !std::isfinite(*p)) return std::string(kUndefined);
  if (*p < 0.001) return "< 0.001";
  return printf_double("%#.3g", *p);
}

std::string row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const std::string& cell : cells) out += " " + cell + " |";
  return out + "\n";
}

std::string separator(std::size_t columns) {
  std::string out = "|";
  for (std::size_t i = 0; i < columns; ++i) out += "---|";
  return out + "\n";
}

template <typename Map>
std::vector<Platform> platforms_of(const Map& map) {
  std::vector<Platform> out;
  for (const auto& entry : map) out.push_back(entry.first);
  return out;
}

std::string table_two(const StudyStatistics& statistics) {
  std::string out =
      "## Table II: weighted error and time per group and platform\n\n"
      "Official trials only; mean ± sample SD (n − 1) per trial; p: two-sided paired "
      "t-test on the participants' means, pairing the participants with both platforms.\n";
  if (statistics.groups.empty()) out += "\nNo official trials.\n";
  for (const auto& [group, platforms] : statistics.groups) {
    const std::vector<Platform> present = platforms_of(platforms);
    std::vector<std::string> header{"Platform", "Trials", "Participants", "Weighted error",
                                    "Time (s)"};
    for (const Platform other : present) header.push_back("p error vs " + std::string(key(other)));
    for (const Platform other : present) header.push_back("p time vs " + std::string(key(other)));
    out += "\n### " + std::string(key(group)) + "\n\n" + row(header) + separator(header.size());
    for (const auto& [platform, summary] : platforms) {
      std::vector<std::string> cells{std::string(key(platform)), std::to_string(summary.trials),
                                     std::to_string(summary.participants),
                                     format_mean_sd(summary.error),
                                     format_mean_sd(summary.time_s)};
      for (const auto* p_values : {&summary.p_error, &summary.p_time}) {
        for (const Platform other : present) {
          const auto p = p_values->find(other);
          cells.push_back(p == p_values->end() ? std::string(kUndefined) : format_p(p->second));
        }
      }
      out += row(cells);
    }
  }
  return out;
}

std::string table_three(const StudyStatistics& statistics) {
  std::string out =
      "\n## Table III: error occurrences per trial and platform\n\n"
      "Official trials of every participant; mean ± sample SD (n − 1) of the count per "
      "trial.\n\n";
  const std::vector<Platform> present = platforms_of(statistics.error_types);
  std::vector<std::string> header{"Error type", "Weight"};
  for (const Platform platform : present) header.emplace_back(key(platform));
  out += row(header) + separator(header.size());
  for (const ErrorType type : kErrorTypes) {
    std::vector<std::string> cells{std::string(label(type)), std::to_string(weight(type))};
    for (const auto& [platform, per_type] : statistics.error_types) {
      cells.push_back(format_mean_sd(per_type[index_of(type)]));
    }
    out += row(cells);
  }
  return out;
}

std::string questionnaire_table(const StudyStatistics& statistics) {
  std::string out =
      "\n## Questionnaire\n\n"
      "Every questionnaire of the platform, 1–10 scale; mean ± sample SD (n − 1).\n\n";
  const std::vector<Platform> present = platforms_of(statistics.tlx);
  std::vector<std::string> header{"Item"};
  for (const Platform platform : present) header.emplace_back(key(platform));
  out += row(header) + separator(header.size());
  for (const TlxItem item : kTlxItems) {
    std::vector<std::string> cells{std::string(label(item))};
    for (const auto& [platform, per_item] : statistics.tlx) {
      cells.push_back(format_mean_sd(per_item[index_of(item)]));
    }
    out += row(cells);
  }
  return out;
}

// ---- csv --------------------------------------------------------------------

// Shortest decimal that reads back to the same double; empty when undefined.
std::string round_trip(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return {};
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), *value);
  return std::string(buffer.data(), result.ptr);
}

struct CsvWriter {
  std::string text = "section,group,platform,other,item,statistic,value\n";
  void add(std::string_view section, std::string_view group, std::string_view platform,
           std::string_view other, std::string_view item, std::string_view statistic,
           const std::string& value) {
    text.append(section).append(",").append(group).append(",").append(platform).append(",");
    text.append(other).append(",").append(item).append(",").append(statistic).append(",");
    text.append(value).append("\n");
  }
  void add_mean_sd(std::string_view section, std::string_view group, std::string_view platform,
                   std::string_view item, std::string_view prefix, const MeanSd& value) {
    add(section, group, platform, {}, item, std::string(prefix) + "mean", round_trip(value.mean));
    add(section, group, platform, {}, item, std::string(prefix) + "sd", round_trip(value.sd));
  }
};

}  // namespace

std::string report_json(const StudyStatistics& statistics) {
  Json report = Json::object();
  Json weights = Json::object();
  for (const ErrorType type : kErrorTypes) weights[std::string(key(type))] = weight(type);
  report["weights"] = weights;

  Json groups = Json::object();
  for (const auto& [group, platforms] : statistics.groups) {
    Json per_platform = Json::object();
    for (const auto& [platform, summary] : platforms) {
      per_platform[std::string(key(platform))] =
          Json{{"trials", summary.trials},
               {"participants", summary.participants},
               {"error", mean_sd_json(summary.error)},
               {"time_s", mean_sd_json(summary.time_s)},
               {"p_error", p_values_json(summary.p_error)},
               {"p_time", p_values_json(summary.p_time)}};
    }
    groups[std::string(key(group))] = per_platform;
  }
  report["groups"] = groups;

  Json error_types = Json::object();
  for (const auto& [platform, per_type] : statistics.error_types) {
    Json types = Json::object();
    for (const ErrorType type : kErrorTypes) {
      types[std::string(key(type))] = mean_sd_json(per_type[index_of(type)]);
    }
    error_types[std::string(key(platform))] = types;
  }
  report["error_types"] = error_types;

  Json tlx = Json::object();
  for (const auto& [platform, per_item] : statistics.tlx) {
    Json items = Json::object();
    for (const TlxItem item : kTlxItems) {
      items[std::string(key(item))] = mean_sd_json(per_item[index_of(item)]);
    }
    tlx[std::string(key(platform))] = items;
  }
  report["tlx"] = tlx;
  return report.dump(2) + "\n";
}

std::string report_markdown(const StudyStatistics& statistics) {
  std::string out = "# Peg-transfer study: results\n\nError weights (Table I): ";
  for (const ErrorType type : kErrorTypes) {
    out += std::string(label(type)) + " " + std::to_string(weight(type)) +
           (type == ErrorType::straw ? ".\n\n" : ", ");
  }
  return out + table_two(statistics) + table_three(statistics) + questionnaire_table(statistics);
}

std::string report_csv(const StudyStatistics& statistics) {
  CsvWriter csv;
  for (const ErrorType type : kErrorTypes) {
    csv.add("weights", {}, {}, {}, key(type), "weight", std::to_string(weight(type)));
  }
  for (const auto& [group, platforms] : statistics.groups) {
    for (const auto& [platform, summary] : platforms) {
      const std::string_view g = key(group);
      const std::string_view p = key(platform);
      csv.add("groups", g, p, {}, {}, "trials", std::to_string(summary.trials));
      csv.add("groups", g, p, {}, {}, "participants", std::to_string(summary.participants));
      csv.add_mean_sd("groups", g, p, {}, "error_", summary.error);
      csv.add_mean_sd("groups", g, p, {}, "time_s_", summary.time_s);
      for (const auto& [other, value] : summary.p_error) {
        csv.add("groups", g, p, key(other), {}, "p_error", round_trip(value));
      }
      for (const auto& [other, value] : summary.p_time) {
        csv.add("groups", g, p, key(other), {}, "p_time", round_trip(value));
      }
    }
  }
  for (const auto& [platform, per_type] : statistics.error_types) {
    for (const ErrorType type : kErrorTypes) {
      csv.add_mean_sd("error_types", {}, key(platform), key(type), {}, per_type[index_of(type)]);
    }
  }
  for (const auto& [platform, per_item] : statistics.tlx) {
    for (const TlxItem item : kTlxItems) {
      csv.add_mean_sd("tlx", {}, key(platform), key(item), {}, per_item[index_of(item)]);
    }
  }
  return csv.text;
}

}  // namespace lapsurgie::study
