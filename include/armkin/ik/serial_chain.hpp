#pragma once
// SerialChain: the moving joints between a model's root and one tip frame, flattened for the fast
// kinematics of numerical IK, with the chain's variables, their limits and a reach bound.
#include <Eigen/Geometry>
#include <vector>

#include "armkin/model.hpp"

namespace armkin {

/// The path root -> tip of a Model as a flat list of moving joints. Fixed joints are folded into
/// the placement of the next moving joint (or of the tip). The chain's *variables* are the entries
/// of q that move the tip (directly or through a mimic joint), in q order. Holds copies only.
class SerialChain {
 public:
  /// One moving joint on the path, in root -> tip order.
  struct Link {
    Eigen::Matrix3d R_prev_joint;  ///< rotation of this joint's frame (at zero motion) in the
                                   ///< previous link's moved frame (the root for the first link)
    Eigen::Vector3d p_prev_joint;  ///< origin of that frame in the previous moved frame, m
    bool rotation_is_identity = false;  ///< R_prev_joint is exactly the identity
    Eigen::Vector3d axis;               ///< unit axis in the joint frame
    int axis_index = -1;                ///< 0, 1, 2 when axis is exactly +-x, +-y, +-z; else -1
    double axis_sign = 1.0;             ///< the sign of that unit axis
    bool prismatic = false;             ///< translation (m) rather than rotation (rad)
    int variable = -1;                  ///< index into the chain's variables
    double gain = 1.0;                  ///< joint value = gain * x[variable] + offset (mimic), SI
    double offset = 0.0;
    int joint = -1;  ///< index into Model::joints()
  };

  /// The most chain variables the numerical solver takes: its damped step solves a dense
  /// N x N system (a 100,000-joint chain would need 80 GB for it).
  static constexpr int kMaxVariables = 1024;

  /// Builds the chain from `model`'s root to `tip_frame`. Throws Error when tip_frame is not a
  /// frame of the model, no moving joint lies between the root and it, or more than
  /// kMaxVariables do.
  SerialChain(const Model& model, int tip_frame);

  /// The tip frame index in the model.
  int tip_frame() const { return tip_frame_; }
  /// Number of chain variables (entries of q that move the tip).
  int variables() const { return static_cast<int>(dofs_.size()); }
  /// Moving joints, root first.
  const std::vector<Link>& links() const { return links_; }
  /// q index of each chain variable (ascending).
  const std::vector<int>& dofs() const { return dofs_; }
  /// Lower and upper bound of each variable (rad or m): the joint's limits intersected with those
  /// of every mimic joint on the chain that follows it; +-inf for continuous joints.
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// True when variable i is unbounded and every joint it drives turns by an integer multiple of
  /// it, so that adding 2 pi to it leaves the tip pose unchanged (it may be wrapped).
  bool wraps(int i) const { return wraps_[static_cast<size_t>(i)] != 0; }
  /// Fixed placement of the tip in the last link's moved frame (m).
  const Eigen::Isometry3d& T_last_tip() const { return T_last_tip_; }

  /// Centre of the reach sphere in the root frame (m): the origin of the first moving joint, which
  /// no joint moves.
  const Eigen::Vector3d& reach_centre() const { return reach_centre_; }
  /// Radius of the reach sphere (m): the sum of the distances between successive joint origins and
  /// to the tip, plus max(|lower|, |upper|) of every prismatic joint. The tip never lies farther
  /// from reach_centre(); +inf when a prismatic joint has an infinite limit.
  double reach_radius() const { return reach_radius_; }

  /// Pose of the tip in the root frame for chain variables x (size variables()).
  Eigen::Isometry3d tip_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const;

 private:
  int tip_frame_ = -1;
  std::vector<Link> links_;
  std::vector<int> dofs_;
  Eigen::VectorXd lower_, upper_;
  std::vector<char> wraps_;
  Eigen::Isometry3d T_last_tip_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d reach_centre_ = Eigen::Vector3d::Zero();
  double reach_radius_ = 0.0;
};

}  // namespace armkin
