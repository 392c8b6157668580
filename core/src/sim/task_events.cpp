#include "lapsurgie/sim/task_events.hpp"

#include <array>
#include <utility>

namespace lapsurgie::sim {
namespace {

constexpr std::array<std::pair<TaskEventKind, std::string_view>, 7> kKeys{{
    {TaskEventKind::touch, "touch"},
    {TaskEventKind::grasp, "grasp"},
    {TaskEventKind::release, "release"},
    {TaskEventKind::placed, "placed"},
    {TaskEventKind::dropped, "dropped"},
    {TaskEventKind::handoff, "handoff"},
    {TaskEventKind::error, "error"},
}};

}  // namespace

std::string_view key(TaskEventKind kind) {
  for (const auto& [k, text] : kKeys) {
    if (k == kind) return text;
  }
  return "error";  // unreachable: every enumerator is listed
}

std::optional<TaskEventKind> parse_task_event_kind(std::string_view text) {
  for (const auto& [k, spelled] : kKeys) {
    if (spelled == text) return k;
  }
  return std::nullopt;
}

}  // namespace lapsurgie::sim
