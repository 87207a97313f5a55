#pragma once
// Closed-form IK of 6R arms, detected from the axis lines of the model (docs/ik.md): a spherical
// wrist (axes 4, 5, 6 meet in a point, axes 2 and 3 parallel: PUMA, KUKA, ABB, Fanuc) or three
// consecutive parallel axes (2, 3, 4, with axes 5 and 6 meeting: the UR family) or a spherical
// wrist with an intersecting shoulder (axes 1 and 2 meet: an SRS 7-DoF arm such as the iiwa with
// one joint locked, IkSolverOptions::locks), each also read from the tip (the Panda or the iiwa
// with joint 7 locked: T^-1 solved on the reversed chain). Every branch, every in-limit +-2 pi
// copy, each polished by Newton steps on the exact model.
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "armkin/ik/result.hpp"
#include "armkin/model.hpp"

namespace armkin {

namespace detail {
struct BatchChain;
}

enum class AnalyticFamily {
  spherical_wrist,        ///< axes 4, 5, 6 meet in a point; axes 2 and 3 parallel
  three_parallel,         ///< axes 2, 3, 4 parallel; axes 5 and 6 meet (UR family)
  intersecting_shoulder,  ///< axes 4, 5, 6 meet in a point; axes 1 and 2 meet in another
};

/// "spherical wrist", "three parallel axes" or "spherical wrist, intersecting shoulder".
std::string_view to_string(AnalyticFamily family);

/// Tolerance of detection: two axes count as parallel when the sine of their angle is at most
/// this, as meeting when their lines pass within this many metres. Chains off by more go to the
/// numerical solver; chains within it are solved for the ideal geometry, then polished on the
/// exact model (residuals ~1e-12).
inline constexpr double kAnalyticAxisTolerance = 1e-6;

/// The chain as a product of exponentials at q = 0, in the root frame.
struct AnalyticStructure {
  AnalyticFamily family = AnalyticFamily::spherical_wrist;
  /// The family fits the chain read from the tip (reversed_chain), not this one: solved for
  /// T_root_tip^-1 there. centre and shoulder are then the reversed chain's (in the tip frame at
  /// q = 0); h, p, M, q_index and the limits stay this chain's.
  bool reversed = false;
  Eigen::Vector3d h[6];  ///< unit axis of each joint
  Eigen::Vector3d p[6];  ///< a point on each axis (the joint origin), m
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();  ///< T_root_tip at q = 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     ///< wrist centre, or axes 5 and 6's meeting
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();   ///< axes 1 and 2's meeting (intersecting)
  int q_index[6] = {0, 0, 0, 0, 0, 0};                  ///< model q index of each joint
  double lower[6] = {}, upper[6] = {};                  ///< limits, rad (+-inf: continuous)
  /// How far the chain lies from its family's ideal geometry, m (detect_analytic measures it;
  /// unknown: +inf): the largest miss of the axes the family has meet, and the sine of the angle
  /// of those it has parallel times the chain's length.
  double ideal_gap_m = std::numeric_limits<double>::infinity();
};

/// The chain read from the tip: T^-1(q) = e^[S'1 q6] ... e^[S'6 q1] M^-1, so its joint i is
/// joint 7 - i of s (its q index and limits) with axis -R_M^T h and point M^-1 p (in the tip
/// frame at q = 0), and its M is s.M^-1. family, reversed, centre and shoulder are copied.
/// Applied twice it gives s back (to rounding).
AnalyticStructure reversed_chain(const AnalyticStructure& s);

/// The sum of the distances from joint point to joint point and on to the tip at q = 0, m: each
/// joint turns what follows it about a line through its point, so the tip stays within this of
/// joint 1's point.
double chain_length(const AnalyticStructure& s);

/// What detection found: the structure, or why no family applies (which axes failed which test,
/// by how much).
struct AnalyticDetection {
  std::optional<AnalyticStructure> structure;
  std::string reason;
};

/// Detects a closed-form family in the chain root -> tip_frame from its axis lines (not the link
/// origins; fixed joints anywhere, any tool offset after the last joint); when none fits, in the
/// chain read from the tip (AnalyticStructure::reversed). The reason says why both failed.
AnalyticDetection detect_analytic(const Model& model, int tip_frame,
                                  double tolerance = kAnalyticAxisTolerance);

/// The closed-form solver of a detected chain. Thread-safe (solves are const).
class AnalyticIk {
 public:
  AnalyticIk(const Model& model, const AnalyticStructure& structure);

  /// Every solution of the pose T_root_tip into `result` (storage reused: once warm, a solve
  /// allocates nothing): each branch, then each +-2 pi copy within limits; valid first, then by
  /// distance to the seed (model q; else mid-limits), deterministic; outside-limit ones name the
  /// joint and excess; at a wrist or alignment singularity the free joint takes the seed's value
  /// (status singular). Unreachable: no solution, distance_outside says by how much.
  /// `position_only`: not served here (IkSolver sends those to the numerical solver).
  void solve(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
             IkResult& result) const;
  IkResult solve(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed = nullptr) const;
  /// The first solution of solve()'s order alone (the same values, found without listing the
  /// other copies and branches): valid and nearest the seed when there is one. Statuses and
  /// unreachable answers as solve(). For paths and batches that follow one branch.
  void solve_nearest(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                     IkResult& result) const;
  /// The solution on the seed's branch, for paths: the closed form follows, at each of its steps,
  /// the root nearest the seed's joint value (one branch instead of up to 8). When that branch
  /// misses the target, or lies more than kTrackGap from the seed on some joint (a seed far from
  /// every solution, or branches that meet near a singularity), the answer is solve_nearest's.
  void solve_tracking(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd& seed,
                      IkResult& result) const;
  /// Largest joint distance (rad) from the seed that solve_tracking accepts from its branch.
  static constexpr double kTrackGap = 0.5;

  /// Most targets solve_nearest_lanes takes at once.
  static constexpr int kLanes = 8;
  /// solve_nearest for up to kLanes targets at once, for batches: the three-parallel family and
  /// the spherical wrist read from the base (the UR arms; PUMA, KUKA, ABB, Fanuc) in vector
  /// lanes, one target per lane (docs/ik.md). Each target i < n that it solves as a regular case
  /// (valid, not singular, reached on the exact chain without polishing, apart from other
  /// branches and from ties of the order) gets its model q (dof values) in q[i] and bit i set in
  /// the answer; the caller answers the others by solve_nearest. seed[i]: model q, or null for
  /// mid-limits. The answer is solve_nearest's solution (the same branch and copies, rounded in
  /// another order: within 1e-12 rad but near singularities, where the two grow apart, up to
  /// 1e-7 rad seen; both reach the target).
  unsigned solve_nearest_lanes(const Eigen::Isometry3d* const* T, const double* const* seed,
                               double* const* q, int n) const;
  /// Whether solve_nearest_lanes serves this chain (else it answers 0).
  bool has_lanes() const { return lanes_ != nullptr; }

  AnalyticFamily family() const { return s_.family; }
  const AnalyticStructure& structure() const { return s_; }
  /// "analytic (" + to_string(family()) + ")", with ", read from the tip" when reversed.
  std::string description() const;
  /// Pose of the tip for the six joint values x (rad), by the product of exponentials.
  Eigen::Isometry3d tip_pose(const double* x) const;

 private:
  enum class Answer { all, nearest, tracking };
  void solve_impl(const Eigen::Isometry3d& T_root_tip, const Eigen::VectorXd* seed,
                  IkResult& result, Answer answer) const;
  /// The status message of a singular answer, naming the joints (shoulder: a free joint of the
  /// arm's first two; else of the wrist).
  void singular_message(bool shoulder, std::string& message) const;
  /// The reference of a solve (chain order, rad): the seed (model q; null: mid-limits), each
  /// value clamped to within 1e6 rad of its limits.
  void reference(const double* seed, double* ref) const;

  AnalyticStructure s_;
  AnalyticStructure family_chain_;  ///< s_, or reversed_chain(s_): what the closed form solves
  int dof_ = 0;
  Eigen::VectorXd default_q_;  ///< model q for the joints off the chain, and the default seed
  std::string names_[6];       ///< joint names (chain order), for messages
  double reach_m_ = 0.0;       ///< the tip lies at most this far from joint 1's point, m
  std::shared_ptr<const detail::BatchChain> lanes_;  ///< solve_nearest_lanes' chain
};

}  // namespace armkin
