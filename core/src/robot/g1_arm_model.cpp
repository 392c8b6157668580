#include "lapsurgie/robot/g1_arm_model.hpp"

#include <atomic>
#include <cstdint>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <stdexcept>

#include "g1_kdl_urdf.hpp"
#include "lapsurgie/io/text_file.hpp"

namespace lapsurgie::robot {

namespace detail {

// The immutable chain every copy of a G1ArmChain shares. It is never
// evaluated itself: KDL::Joint caches its last pose in `mutable` members,
// so two threads evaluating one KDL::Chain would race. Each thread
// evaluates its own copy instead (Workspace below).
struct G1KdlSharedChain {
  KDL::Chain chain;      ///< 10 joints: waist yaw, roll, pitch, then the arm's 7
  std::uint64_t id = 0;  ///< unique per chain, never reused (keys the per-thread copies)
};

}  // namespace detail

namespace {

using detail::G1KdlSharedChain;

constexpr unsigned kJointCount = 10;
constexpr unsigned kWaistCount = 3;

std::uint64_t next_chain_id() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

// One thread's evaluator of one chain: its own copy of the KDL chain, the
// solvers bound to that copy and their scratch, all allocated once, so a
// solve does not touch the heap. Heap-held and never moved: the solvers keep
// a reference to `chain`.
struct Workspace {
  explicit Workspace(const G1KdlSharedChain& impl)
      : id(impl.id), chain(impl.chain), fk(chain), jac_solver(chain), q(kJointCount), jacobian(kJointCount) {}
  std::uint64_t id;
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::JntArray q;
  KDL::Jacobian jacobian;
  KDL::Frame frame;
};

// A few workspaces per thread (the bridge uses two chains; tests may use
// more, which only costs a rebuild on a miss). thread_local is what makes
// the const evaluation methods safe from any number of threads, on copies
// of one chain or on the same object.
constexpr std::size_t kWorkspacesPerThread = 4;

Workspace& workspace_for(const G1KdlSharedChain& impl) {
  thread_local std::array<std::unique_ptr<Workspace>, kWorkspacesPerThread> workspaces;
  thread_local std::size_t next_victim = 0;
  for (auto& workspace : workspaces) {
    if (workspace && workspace->id == impl.id) return *workspace;
  }
  auto& slot = workspaces[next_victim];
  next_victim = (next_victim + 1) % kWorkspacesPerThread;
  slot = std::make_unique<Workspace>(impl);
  return *slot;
}

Workspace& load_joints(const G1KdlSharedChain* impl, const WaistVector& waist, const ArmVector& q) {
  if (impl == nullptr) throw std::logic_error("G1ArmChain: not read from a URDF (use G1Model)");
  Workspace& workspace = workspace_for(*impl);
  workspace.q.data.head<kWaistCount>() = waist;
  workspace.q.data.tail<7>() = q;
  return workspace;
}

Eigen::Isometry3d to_eigen(const KDL::Frame& frame) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = frame.M(r, c);
    out.translation()(r) = frame.p(r);
  }
  return out;
}

// KDL fails only on sizes, fixed here: a failure is a defect, not an input.
void check(int kdl_status, const char* what) {
  if (kdl_status < 0) throw std::logic_error(std::string("G1ArmChain: KDL ") + what + " failed");
}

}  // namespace

struct G1ArmChain::Impl : detail::G1KdlSharedChain {};

Eigen::Isometry3d G1ArmChain::pelvis_T_wrist(const WaistVector& waist, const ArmVector& q) const {
  Workspace& workspace = load_joints(impl_.get(), waist, q);
  check(workspace.fk.JntToCart(workspace.q, workspace.frame), "forward kinematics");
  return to_eigen(workspace.frame);
}

Eigen::Isometry3d G1ArmChain::pelvis_T_wrist(const WaistVector& waist, const ArmVector& q,
                                             ArmJacobian& jacobian) const {
  Workspace& workspace = load_joints(impl_.get(), waist, q);
  check(workspace.fk.JntToCart(workspace.q, workspace.frame), "forward kinematics");
  // KDL's Jacobian: base (pelvis) frame, reference point the chain's tip
  // (the wrist origin), rows linear then angular; the waist's 3 columns are
  // left out (the waist is held, not solved for).
  check(workspace.jac_solver.JntToJac(workspace.q, workspace.jacobian), "Jacobian");
  jacobian = workspace.jacobian.data.rightCols<7>();
  return to_eigen(workspace.frame);
}

Expected<G1Model> G1Model::parse(std::string_view urdf_xml, std::string_view source) {
  auto read = detail::read_g1_urdf(urdf_xml, source);
  if (!read) return read.error();
  G1Model model;
  model.robot_name_ = read.value().robot_name;
  model.source_ = std::string(source);
  for (const teleop::Arm side : teleop::kArms) {
    detail::G1UrdfArm& arm = read.value().arms[teleop::index_of(side)];
    G1ArmChain& chain = model.arms_[teleop::index_of(side)];
    chain.side_ = side;
    chain.joint_names_ = arm.joint_names;
    chain.waist_names_ = arm.waist_names;
    chain.limits_ = arm.limits;
    chain.waist_limits_ = arm.waist_limits;
    auto impl = std::make_shared<G1ArmChain::Impl>();
    impl->chain = std::move(arm.chain);
    impl->id = next_chain_id();
    chain.impl_ = std::move(impl);
  }
  return model;
}

Expected<G1Model> G1Model::load(const std::filesystem::path& urdf_file) {
  auto text = io::read_text_file(urdf_file);
  if (!text) return text.error();
  return parse(text.value(), urdf_file.string());
}

const G1Model& G1Model::shipped() {
  // The shipped file is checked by the tests; failing here is a build defect.
  static const G1Model model = [] {
    auto parsed = parse(shipped_g1_urdf(), shipped_g1_urdf_name());
    if (!parsed) throw std::logic_error(parsed.error().message);
    return std::move(parsed).value();
  }();
  return model;
}

}  // namespace lapsurgie::robot
