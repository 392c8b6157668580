#include "lapsurgie/sim/scene_snapshot.hpp"

namespace lapsurgie::sim {

bool SceneMailbox::offer(const SceneSnapshot& snapshot) {
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;
  latest_ = snapshot;
  return true;
}

std::optional<SceneSnapshot> SceneMailbox::latest() const {
  const std::lock_guard lock(mutex_);
  return latest_;
}

}  // namespace lapsurgie::sim
