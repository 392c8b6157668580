#pragma once
// The forward map without input validation, for callers that validated the
// profile once and built the pose themselves (the inverse map's verification).

#include "lapsurgie/kinematics/forward_map.hpp"

namespace lapsurgie::kinematics::detail {

ForwardResult forward_map_unchecked(const InstrumentProfile& profile,
                                    const Eigen::Isometry3d& base_T_h1,
                                    const Eigen::Vector3d& base_p_rcm) noexcept;

}  // namespace lapsurgie::kinematics::detail
