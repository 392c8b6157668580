#pragma once
// The peg-transfer study's vocabulary (docs/study.md): groups, platforms,
// the six weighted error types of the paper's Table I, trials and the
// five-item questionnaire. Plain values; the database, the CSV files, the
// statistics and the console's study view all speak it.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lapsurgie::study {

enum class Group { novice, surgeon };
enum class Platform { humanoid, dvrk, manual };
enum class ErrorType { failed_pickup, stretch_pegs, stretch_handoff, drop, collision, straw };
enum class TlxItem { mental, physical, accuracy, feedback, overall };

inline constexpr std::array<Group, 2> kGroups{Group::novice, Group::surgeon};
inline constexpr std::array<Platform, 3> kPlatforms{Platform::humanoid, Platform::dvrk,
                                                    Platform::manual};
inline constexpr std::array<ErrorType, 6> kErrorTypes{
    ErrorType::failed_pickup, ErrorType::stretch_pegs, ErrorType::stretch_handoff,
    ErrorType::drop,          ErrorType::collision,    ErrorType::straw};
inline constexpr std::array<TlxItem, 5> kTlxItems{TlxItem::mental, TlxItem::physical,
                                                  TlxItem::accuracy, TlxItem::feedback,
                                                  TlxItem::overall};

/// "novice" | "surgeon".
[[nodiscard]] std::string_view key(Group group);
/// "Humanoid" | "dVRK" | "Manual" (the CSV's and the report's spelling).
[[nodiscard]] std::string_view key(Platform platform);
/// "failed_pickup" | "stretch_pegs" | "stretch_handoff" | "drop" | "collision" | "straw".
[[nodiscard]] std::string_view key(ErrorType type);
/// "mental" | "physical" | "accuracy" | "feedback" | "overall".
[[nodiscard]] std::string_view key(TlxItem item);
/// What a person reads: "Failed pick-up", "Stretch ring on pegs", …
[[nodiscard]] std::string_view label(ErrorType type);
[[nodiscard]] std::string_view label(TlxItem item);

/// Exact, case-sensitive inverses of key(); nullopt for anything else.
[[nodiscard]] std::optional<Group> parse_group(std::string_view text);
[[nodiscard]] std::optional<Platform> parse_platform(std::string_view text);
[[nodiscard]] std::optional<ErrorType> parse_error_type(std::string_view text);
[[nodiscard]] std::optional<TlxItem> parse_tlx_item(std::string_view text);

/// The paper's Table I weights: 2, 2, 4, 5, 3, 3.
[[nodiscard]] int weight(ErrorType type);

[[nodiscard]] constexpr std::size_t index_of(ErrorType type) { return static_cast<std::size_t>(type); }
[[nodiscard]] constexpr std::size_t index_of(Platform platform) { return static_cast<std::size_t>(platform); }
[[nodiscard]] constexpr std::size_t index_of(Group group) { return static_cast<std::size_t>(group); }
[[nodiscard]] constexpr std::size_t index_of(TlxItem item) { return static_cast<std::size_t>(item); }

/// Occurrences of each error type in one trial, by index_of(ErrorType).
using ErrorCounts = std::array<int, 6>;

/// Σ weight × count.
[[nodiscard]] int weighted_error(const ErrorCounts& counts);

struct Participant {
  std::string code;  ///< pseudonymous, e.g. "N01"; never a name
  Group group = Group::novice;
};

struct Trial {
  std::string participant;  ///< Participant::code
  Platform platform = Platform::humanoid;
  int number = 1;           ///< 1-based within (participant, platform, official)
  bool official = true;     ///< false: a training trial
  double time_s = 0.0;      ///< first ring touched → last ring placed
  ErrorCounts errors{};
};

/// One participant's answers after one platform, each on the 1–10 scale.
struct Questionnaire {
  std::string participant;
  Platform platform = Platform::humanoid;
  std::array<double, 5> scores{};  ///< by index_of(TlxItem)
};

/// Everything a study holds, as the statistics and the CSV files see it.
struct StudyData {
  std::vector<Participant> participants;
  std::vector<Trial> trials;
  std::vector<Questionnaire> questionnaires;
};

}  // namespace lapsurgie::study
