#pragma once
// The three core sessions behind the worker's SessionAdapter.

#include <memory>
#include <string>

#include "lapsurgie/calibration/sessions.hpp"
#include "lapsurgie/ui/calibration/calibration_worker.hpp"

namespace lapsurgie::ui::calibration::detail {

std::unique_ptr<SessionAdapter> make_intrinsics_adapter(lapsurgie::calibration::IntrinsicsSession session);
std::unique_ptr<SessionAdapter> make_rcm_adapter(lapsurgie::calibration::RcmSession session);
/// Frames without a tip pose, or taken while the tool moved, are refused
/// here (the session trusts its caller on that) with the target still drawn.
std::unique_ptr<SessionAdapter> make_registration_adapter(lapsurgie::calibration::RegistrationSession session);

}  // namespace lapsurgie::ui::calibration::detail
