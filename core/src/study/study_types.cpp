// The study's vocabulary: keys as the CSV files and the report spell them,
// labels as a person reads them, and the paper's Table I weights
// (docs/study.md).

#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::study {

namespace {

// Inverse of key() over an enumeration's listed values.
template <typename Enum, std::size_t N>
std::optional<Enum> parse_key(const std::array<Enum, N>& values, std::string_view text) {
  for (const Enum value : values) {
    if (key(value) == text) return value;
  }
  return std::nullopt;
}

}  // namespace

std::string_view key(Group group) {
  switch (group) {
    case Group::novice: return "novice";
    case Group::surgeon: return "surgeon";
  }
  return "?";
}

std::string_view key(Platform platform) {
  switch (platform) {
    case Platform::humanoid: return "Humanoid";
    case Platform::dvrk: return "dVRK";
    case Platform::manual: return "Manual";
  }
  return "?";
}

std::string_view key(ErrorType type) {
  switch (type) {
    case ErrorType::failed_pickup: return "failed_pickup";
    case ErrorType::stretch_pegs: return "stretch_pegs";
    case ErrorType::stretch_handoff: return "stretch_handoff";
    case ErrorType::drop: return "drop";
    case ErrorType::collision: return "collision";
    case ErrorType::straw: return "straw";
  }
  return "?";
}

std::string_view key(TlxItem item) {
  switch (item) {
    case TlxItem::mental: return "mental";
    case TlxItem::physical: return "physical";
    case TlxItem::accuracy: return "accuracy";
    case TlxItem::feedback: return "feedback";
    case TlxItem::overall: return "overall";
  }
  return "?";
}

std::string_view label(ErrorType type) {
  switch (type) {
    case ErrorType::failed_pickup: return "Failed pick-up";
    case ErrorType::stretch_pegs: return "Stretch ring on pegs";
    case ErrorType::stretch_handoff: return "Stretch ring during hand-off";
    case ErrorType::drop: return "Drop ring outside the pegs";
    case ErrorType::collision: return "Collision with pegs, ground or the other tool";
    case ErrorType::straw: return "Straw displacement";
  }
  return "?";
}

std::string_view label(TlxItem item) {
  switch (item) {
    case TlxItem::mental: return "Mental demand";
    case TlxItem::physical: return "Physical demand";
    case TlxItem::accuracy: return "Motion accuracy";
    case TlxItem::feedback: return "Feedback quality";
    case TlxItem::overall: return "Overall performance";
  }
  return "?";
}

std::optional<Group> parse_group(std::string_view text) { return parse_key(kGroups, text); }
std::optional<Platform> parse_platform(std::string_view text) {
  return parse_key(kPlatforms, text);
}
std::optional<ErrorType> parse_error_type(std::string_view text) {
  return parse_key(kErrorTypes, text);
}
std::optional<TlxItem> parse_tlx_item(std::string_view text) { return parse_key(kTlxItems, text); }

int weight(ErrorType type) {
  switch (type) {
    case ErrorType::failed_pickup: return 2;
    case ErrorType::stretch_pegs: return 2;
    case ErrorType::stretch_handoff: return 4;
    case ErrorType::drop: return 5;
    case ErrorType::collision: return 3;
    case ErrorType::straw: return 3;
  }
  return 0;
}

int weighted_error(const ErrorCounts& counts) {
  int total = 0;
  for (const ErrorType type : kErrorTypes) total += weight(type) * counts[index_of(type)];
  return total;
}

}  // namespace lapsurgie::study
