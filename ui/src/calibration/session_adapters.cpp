#include "session_adapters.hpp"

#include <optional>
#include <utility>

namespace lapsurgie::ui::calibration::detail {
namespace {

namespace cal = lapsurgie::calibration;

/// A session of type S; `Add` calls its add_frame for a wizard frame, and
/// `Precheck` may refuse a frame before the session sees it.
template <typename S, typename Add, typename Precheck>
class TypedAdapter final : public SessionAdapter {
 public:
  TypedAdapter(S session, Add add, Precheck precheck)
      : session_(std::move(session)), add_(std::move(add)), precheck_(std::move(precheck)) {}

  cal::FrameCheck add(const CalibrationFrame& frame, std::string name) override {
    if (std::optional<cal::FrameCheck> refusal = precheck_(session_, frame)) {
      ++own_refusals_;
      own_reason_ = refusal->reason;
      last_refusal_is_own_ = true;
      return *refusal;
    }
    cal::FrameCheck check = add_(session_, frame, std::move(name));
    if (!check.kept()) last_refusal_is_own_ = false;
    return check;
  }

  cal::FrameCheck trial(const CalibrationFrame& frame, std::string name, bool keep_if_kept) override {
    if (std::optional<cal::FrameCheck> refusal = precheck_(session_, frame)) return *refusal;
    S copy = session_;
    cal::FrameCheck check = add_(copy, frame, std::move(name));
    if (keep_if_kept && check.kept()) session_ = std::move(copy);
    return check;
  }

  [[nodiscard]] cal::SessionProgress progress() const override {
    cal::SessionProgress progress = session_.progress();
    progress.frames_refused += own_refusals_;
    if (last_refusal_is_own_) progress.last_reason = own_reason_;
    return progress;
  }

  [[nodiscard]] SolveOutcome solve(cal::UnixMillis now) const override {
    SolveOutcome outcome;
    auto result = session_.solve(now);
    if (result) {
      outcome.solution = std::move(result).value();
    } else {
      outcome.refusal = QString::fromStdString(result.error().message);
    }
    return outcome;
  }

  void clear() override {
    session_.clear();
    own_refusals_ = 0;
    own_reason_.clear();
    last_refusal_is_own_ = false;
  }

 private:
  S session_;
  Add add_;
  Precheck precheck_;
  int own_refusals_ = 0;
  std::string own_reason_;
  bool last_refusal_is_own_ = false;
};

template <typename S, typename Add, typename Precheck>
std::unique_ptr<SessionAdapter> adapter(S session, Add add, Precheck precheck) {
  return std::make_unique<TypedAdapter<S, Add, Precheck>>(std::move(session), std::move(add), std::move(precheck));
}

template <typename S>
std::optional<cal::FrameCheck> no_precheck(const S& /*session*/, const CalibrationFrame& /*frame*/) {
  return std::nullopt;
}

}  // namespace

std::unique_ptr<SessionAdapter> make_intrinsics_adapter(cal::IntrinsicsSession session) {
  return adapter(
      std::move(session),
      [](cal::IntrinsicsSession& s, const CalibrationFrame& frame, std::string name) {
        return s.add_frame(frame.gray.view(), std::move(name));
      },
      &no_precheck<cal::IntrinsicsSession>);
}

std::unique_ptr<SessionAdapter> make_rcm_adapter(cal::RcmSession session) {
  return adapter(
      std::move(session),
      [](cal::RcmSession& s, const CalibrationFrame& frame, std::string name) {
        return s.add_frame(frame.gray.view(), std::move(name));
      },
      &no_precheck<cal::RcmSession>);
}

std::unique_ptr<SessionAdapter> make_registration_adapter(cal::RegistrationSession session) {
  return adapter(
      std::move(session),
      [](cal::RegistrationSession& s, const CalibrationFrame& frame, std::string name) {
        return s.add_frame(frame.gray.view(), *frame.tip.base_T_tip, std::move(name));
      },
      [](const cal::RegistrationSession& s, const CalibrationFrame& frame) -> std::optional<cal::FrameCheck> {
        if (frame.tip.base_T_tip && frame.tip.still) return std::nullopt;
        cal::FrameCheck refusal;
        // Still drawn, so the technician sees the target is found.
        refusal.detection = cal::detect_charuco(frame.gray.view(), s.target(), &s.intrinsics());
        if (!frame.tip.base_T_tip) {
          refusal.verdict = cal::FrameVerdict::no_pose;
          refusal.reason = "no tip pose from the robot for this image: is the robot connected and its right arm "
                           "reporting its wrist pose?";
        } else {
          refusal.verdict = cal::FrameVerdict::inconsistent;
          refusal.reason = "tool moving: hold the instrument still until the image is taken";
        }
        return refusal;
      });
}

}  // namespace lapsurgie::ui::calibration::detail
