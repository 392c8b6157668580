#include "lapsurgie/sim/arm_statistics.hpp"

namespace lapsurgie::sim {

bool ArmStatistics::note_refusal(const std::string& message) {
  const std::uint64_t refusals = commands_refused + jaw_refused;  // including this one
  if (first_refusals.size() < kKeptRefusals) first_refusals.push_back(message);
  return refusals <= kKeptRefusals || refusals % 1000 == 0;
}

}  // namespace lapsurgie::sim
