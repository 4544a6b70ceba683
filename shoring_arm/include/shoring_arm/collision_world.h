// The arm's collision world: the robot's links as FCL primitives from the URDF, self-collision
// with an allowed-collision matrix, the environment as an OctoMap octree (fcl::OcTree) plus
// exact boxes, and an optional block held in the gripper. isValid() is const and thread-safe.
#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "shoring_arm/robot_model.h"

namespace shoring_arm {

// Pairs of robot parts whose contact is never checked. Index kAttached stands for the held
// block.
class AllowedCollisionMatrix {
 public:
  static constexpr int kAttached = -2;
  void allow(int a, int b) { pairs_.insert(key(a, b)); }
  bool allowed(int a, int b) const { return pairs_.count(key(a, b)) > 0; }
  size_t size() const { return pairs_.size(); }

 private:
  static std::pair<int, int> key(int a, int b) {
    return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  }
  std::set<std::pair<int, int>> pairs_;
};

// Limits of makeOctree: the resolution, and the cells one box may cover (InputError beyond).
constexpr double kMinOctreeResolutionM = 1e-3;
constexpr double kMaxOctreeResolutionM = 1.0;
constexpr double kMaxOctreeBoxCells = 2e6;

// Builds an octree of the given resolution whose occupied cells cover the boxes and the points;
// InputError for a resolution out of range, a box that is not finite or covers more than
// kMaxOctreeBoxCells cells.
std::shared_ptr<octomap::OcTree> makeOctree(const std::vector<Box>& boxes,
                                            const std::vector<Eigen::Vector3d>& points_m,
                                            double resolution_m);

// One point per occupied cell of an octree of the given resolution over the points (the cell
// centres; a pruned leaf gives one point per cell it covers), so that a later octree of the same
// resolution holds the same cells. Non-finite points are skipped.
std::vector<Eigen::Vector3d> occupiedCells(const std::vector<Eigen::Vector3d>& points_m,
                                           double resolution_m);

// The points that do not lie on the robot in configuration q (gripper at gripper_opening_m):
// every point within padding_m of a link's primitive is dropped (a sensor's view of the arm).
std::vector<Eigen::Vector3d> removeRobotPoints(const RobotModel& model, const JointValues& q,
                                               double gripper_opening_m,
                                               const std::vector<Eigen::Vector3d>& points_m,
                                               double padding_m);

class CollisionWorld {
 public:
  // The default allowed-collision matrix: links that never move against each other (all fixed
  // to the base), adjacent links (joined by a joint, skipping links without geometry), links
  // that touch in every one or in none of `acm_samples` random configurations, and the
  // gripper's links with the held block.
  explicit CollisionWorld(std::shared_ptr<const RobotModel> model, int acm_samples = 10000);

  const RobotModel& model() const { return *model_; }
  const AllowedCollisionMatrix& acm() const { return acm_; }

  // -- environment (not thread-safe: change the world only while nobody plans in it) -------
  // An exact box (e.g. a block of the abstract state). Replaces an object of the same id.
  void addBox(const Box& box);
  bool removeObject(const std::string& id);
  bool hasObject(const std::string& id) const;
  std::vector<std::string> objectIds() const;
  // The environment map; nullptr removes it.
  void setOctree(std::shared_ptr<const octomap::OcTree> octree);
  bool hasOctree() const { return octree_ != nullptr; }

  // A block in the gripper: `box.pose` is its pose in the tool (tip link) frame.
  void attachBox(const Box& box_in_tool);
  void detach();
  bool hasAttached() const { return attached_.has_value(); }
  const Box& attached() const { return attached_box_; }

  void setGripperOpening(double opening_m) { gripper_opening_m_ = opening_m; }
  double gripperOpening() const { return gripper_opening_m_; }

  // -- checks (const, thread-safe) -------------------------------------------------------
  // True when q is within the joint limits and nothing collides.
  bool isValid(const JointValues& q) const;
  // "" when valid, otherwise what collides first, e.g. "arm_4_link with tower_l1_1".
  std::string firstContact(const JointValues& q) const;
  // Checks the straight joint-space segment a -> b at steps of at most resolution_rad.
  bool isMotionValid(const JointValues& a, const JointValues& b, double resolution_rad) const;

 private:
  struct Part {
    std::shared_ptr<const fcl::CollisionGeometryd> geometry;
    Eigen::Isometry3d origin;  // in the owning frame (link, tool, or world)
    Eigen::Vector3d centre;    // bounding sphere in the geometry's frame
    double radius = 0.0;
  };
  struct Object {
    std::string id;
    Part part;
  };
  static Part makePart(std::shared_ptr<const fcl::CollisionGeometryd> geometry,
                       const Eigen::Isometry3d& origin);
  // Returns the description of the first contact, or "" (stop_at_first is always true).
  std::string check(const JointValues& q) const;
  static bool collide(const Part& a, const Eigen::Isometry3d& frame_a, const Part& b,
                      const Eigen::Isometry3d& frame_b);
  void buildAcm(int samples);

  std::shared_ptr<const RobotModel> model_;
  std::vector<std::vector<Part>> link_parts_;  // per link index
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<int> moving_links_;            // links checked against the environment
  std::vector<int> attached_checked_links_;  // links checked against the held block
  AllowedCollisionMatrix acm_;
  std::vector<Object> objects_;
  std::shared_ptr<const fcl::CollisionGeometryd> octree_;
  Part octree_part_;
  std::optional<Part> attached_;
  Box attached_box_;
  double gripper_opening_m_ = 0.0;
};

}  // namespace shoring_arm
