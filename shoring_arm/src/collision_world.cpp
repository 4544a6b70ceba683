#include "shoring_arm/collision_world.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace shoring_arm {
namespace {

fcl::Transform3d toFcl(const Eigen::Isometry3d& pose) {
  fcl::Transform3d out = fcl::Transform3d::Identity();
  out.linear() = pose.linear();
  out.translation() = pose.translation();
  return out;
}

void checkBox(const Box& box) {
  if (!(box.size_m.minCoeff() > 0.0) || !box.size_m.allFinite()) {
    throw InputError("box '" + box.id + "' needs three positive edge lengths");
  }
  if (!box.pose.matrix().allFinite())
    throw InputError("box '" + box.id + "' has a non-finite pose");
}

}  // namespace

std::shared_ptr<octomap::OcTree> makeOctree(const std::vector<Box>& boxes,
                                            const std::vector<Eigen::Vector3d>& points_m,
                                            double resolution_m) {
  if (!(resolution_m >= kMinOctreeResolutionM && resolution_m <= kMaxOctreeResolutionM)) {
    std::ostringstream text;
    text << "the octree resolution " << resolution_m << " m is not a finite number in ["
         << kMinOctreeResolutionM << ", " << kMaxOctreeResolutionM << "]";
    throw InputError(text.str());
  }
  // The cells a box covers are counted (in double: a 1e8 m box overflows an int) before one is
  // marked, so a huge box is refused instead of filling the tree for hours.
  for (const Box& box : boxes) {
    checkBox(box);
    const Eigen::Vector3d cells = (box.size_m / resolution_m).array().ceil();
    if (!(cells.prod() <= kMaxOctreeBoxCells)) {
      std::ostringstream text;
      text << "box '" << box.id << "' of " << box.size_m.x() << " x " << box.size_m.y() << " x "
           << box.size_m.z() << " m covers " << cells.prod() << " octree cells of " << resolution_m
           << " m, more than " << kMaxOctreeBoxCells;
      throw InputError(text.str());
    }
  }
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  for (const Box& box : boxes) {
    // Mark every cell whose centre lies in the box, sampling at half the resolution so that no
    // cell the box covers is skipped.
    const double step = 0.5 * resolution_m;
    const Eigen::Vector3d half = 0.5 * box.size_m;
    const Eigen::Vector3i count = (box.size_m / step).array().ceil().cast<int>() + 1;
    for (int i = 0; i < count.x(); ++i) {
      for (int j = 0; j < count.y(); ++j) {
        for (int k = 0; k < count.z(); ++k) {
          const Eigen::Vector3d local(std::min(-half.x() + i * step, half.x()),
                                      std::min(-half.y() + j * step, half.y()),
                                      std::min(-half.z() + k * step, half.z()));
          const Eigen::Vector3d p = box.pose * local;
          tree->updateNode(octomap::point3d(p.x(), p.y(), p.z()), true, true);
        }
      }
    }
  }
  for (const Eigen::Vector3d& p : points_m) {
    if (!p.allFinite()) throw InputError("a point of the cloud is not finite");
    tree->updateNode(octomap::point3d(p.x(), p.y(), p.z()), true, true);
  }
  tree->updateInnerOccupancy();
  return tree;
}

namespace {
// Whether a point (in the shape's frame) lies within padding of the primitive.
bool insideShape(const fcl::CollisionGeometryd& geometry, const Eigen::Vector3d& p,
                 double padding) {
  if (const auto* box = dynamic_cast<const fcl::Boxd*>(&geometry)) {
    return ((p.cwiseAbs() - 0.5 * box->side).array() <= padding).all();
  }
  if (const auto* cylinder = dynamic_cast<const fcl::Cylinderd*>(&geometry)) {
    return std::abs(p.z()) <= 0.5 * cylinder->lz + padding &&
           std::hypot(p.x(), p.y()) <= cylinder->radius + padding;
  }
  if (const auto* sphere = dynamic_cast<const fcl::Sphered*>(&geometry)) {
    return p.norm() <= sphere->radius + padding;
  }
  return false;
}
}  // namespace

std::vector<Eigen::Vector3d> occupiedCells(const std::vector<Eigen::Vector3d>& points_m,
                                           double resolution_m) {
  std::vector<Eigen::Vector3d> finite;
  finite.reserve(points_m.size());
  for (const auto& p : points_m) {
    if (p.allFinite()) finite.push_back(p);
  }
  std::vector<Eigen::Vector3d> cells;
  if (finite.empty()) return cells;
  const auto tree = makeOctree({}, finite, resolution_m);
  for (auto leaf = tree->begin_leafs(); leaf != tree->end_leafs(); ++leaf) {
    if (!tree->isNodeOccupied(*leaf)) continue;
    const int per_side = std::max(1, static_cast<int>(std::lround(leaf.getSize() / resolution_m)));
    const double corner = -0.5 * leaf.getSize() + 0.5 * resolution_m;
    for (int i = 0; i < per_side; ++i) {
      for (int j = 0; j < per_side; ++j) {
        for (int k = 0; k < per_side; ++k) {
          cells.emplace_back(leaf.getX() + corner + i * resolution_m,
                             leaf.getY() + corner + j * resolution_m,
                             leaf.getZ() + corner + k * resolution_m);
        }
      }
    }
  }
  return cells;
}

std::vector<Eigen::Vector3d> removeRobotPoints(const RobotModel& model, const JointValues& q,
                                               double gripper_opening_m,
                                               const std::vector<Eigen::Vector3d>& points_m,
                                               double padding_m) {
  std::vector<Eigen::Isometry3d> poses;
  model.linkPoses(q, gripper_opening_m, poses);
  std::vector<std::pair<const fcl::CollisionGeometryd*, Eigen::Isometry3d>> shapes;
  for (size_t i = 0; i < model.links().size(); ++i) {
    for (const auto& shape : model.links()[i].shapes) {
      shapes.emplace_back(shape.geometry.get(), (poses[i] * shape.origin).inverse());
    }
  }
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(points_m.size());
  for (const auto& point : points_m) {
    const bool on_robot = std::any_of(shapes.begin(), shapes.end(), [&](const auto& shape) {
      return insideShape(*shape.first, shape.second * point, padding_m);
    });
    if (!on_robot) kept.push_back(point);
  }
  return kept;
}

CollisionWorld::Part CollisionWorld::makePart(
    std::shared_ptr<const fcl::CollisionGeometryd> geometry, const Eigen::Isometry3d& origin) {
  // computeLocalAABB() fills the bounding box used by the sphere pre-check; called once here so
  // that the geometry stays constant (and shareable between threads) afterwards.
  auto mutable_geometry = std::const_pointer_cast<fcl::CollisionGeometryd>(geometry);
  mutable_geometry->computeLocalAABB();
  Part part;
  part.geometry = geometry;
  part.origin = origin;
  part.centre = geometry->aabb_center;
  part.radius = geometry->aabb_radius;
  return part;
}

CollisionWorld::CollisionWorld(std::shared_ptr<const RobotModel> model, int acm_samples)
    : model_(std::move(model)) {
  const auto& links = model_->links();
  link_parts_.resize(links.size());
  for (size_t i = 0; i < links.size(); ++i) {
    for (const auto& shape : links[i].shapes) {
      link_parts_[i].push_back(makePart(shape.geometry, shape.origin));
    }
  }
  gripper_opening_m_ = model_->maxGripperOpeningM();
  buildAcm(acm_samples);
}

void CollisionWorld::buildAcm(int samples) {
  const auto& links = model_->links();
  const int n = static_cast<int>(links.size());
  // Nearest ancestor with geometry: links joined through frames without geometry are adjacent.
  auto geometricParent = [&](int i) {
    int p = links[i].parent;
    while (p >= 0 && link_parts_[p].empty()) p = links[p].parent;
    return p;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!links[i].moves_with_arm && !links[j].moves_with_arm) acm_.allow(i, j);
    }
    const int p = geometricParent(i);
    if (p >= 0) acm_.allow(i, p);
  }
  // The gripper: its fingers and body hold the block.
  const int tip = model_->tipIndex();
  const int hand = geometricParent(tip);
  for (int i = 0; i < n; ++i) {
    if (i == hand || links[i].finger_sign != 0) acm_.allow(i, AllowedCollisionMatrix::kAttached);
  }
  for (int i = 0; i < n; ++i) {
    if (links[i].finger_sign == 0) continue;
    for (int j = 0; j < n; ++j) {
      if (links[j].finger_sign != 0) acm_.allow(i, j);  // the fingers close onto each other
    }
  }

  std::vector<std::pair<int, int>> candidates;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!link_parts_[i].empty() && !link_parts_[j].empty() && !acm_.allowed(i, j)) {
        candidates.emplace_back(i, j);
      }
    }
  }
  // Pairs that touch in every sampled configuration are built that way (parts of one module)...
  if (samples > 0) {
    std::vector<int> hits(candidates.size(), 0);
    std::mt19937 rng(11);
    std::vector<Eigen::Isometry3d> poses;
    for (int s = 0; s < samples; ++s) {
      JointValues q;
      for (int k = 0; k < kArmDof; ++k) {
        std::uniform_real_distribution<double> dist(model_->limits()[k].lower_rad,
                                                    model_->limits()[k].upper_rad);
        q[k] = dist(rng);
      }
      model_->linkPoses(q, gripper_opening_m_, poses);
      for (size_t c = 0; c < candidates.size(); ++c) {
        const auto [a, b] = candidates[c];
        bool touching = false;
        for (const Part& pa : link_parts_[a]) {
          for (const Part& pb : link_parts_[b])
            touching = touching || collide(pa, poses[a], pb, poses[b]);
        }
        hits[c] += touching ? 1 : 0;
      }
    }
    // ... and pairs that never touch in any of them cannot reach each other (MoveIt's
    // "never in collision"): checking them would only cost time.
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (hits[c] == samples || hits[c] == 0) {
        acm_.allow(candidates[c].first, candidates[c].second);
      }
    }
  }
  for (const auto& pair : candidates) {
    if (!acm_.allowed(pair.first, pair.second)) self_pairs_.push_back(pair);
  }
  for (int i = 0; i < n; ++i) {
    if (link_parts_[i].empty()) continue;
    if (links[i].moves_with_arm) moving_links_.push_back(i);
    if (!acm_.allowed(i, AllowedCollisionMatrix::kAttached)) attached_checked_links_.push_back(i);
  }
}

void CollisionWorld::addBox(const Box& box) {
  checkBox(box);
  removeObject(box.id);
  auto geometry = std::make_shared<fcl::Boxd>(box.size_m.x(), box.size_m.y(), box.size_m.z());
  objects_.push_back({box.id, makePart(geometry, box.pose)});
}

bool CollisionWorld::removeObject(const std::string& id) {
  auto it = std::remove_if(objects_.begin(), objects_.end(),
                           [&](const Object& object) { return object.id == id; });
  const bool found = it != objects_.end();
  objects_.erase(it, objects_.end());
  return found;
}

bool CollisionWorld::hasObject(const std::string& id) const {
  return std::any_of(objects_.begin(), objects_.end(),
                     [&](const Object& object) { return object.id == id; });
}

std::vector<std::string> CollisionWorld::objectIds() const {
  std::vector<std::string> ids;
  for (const Object& object : objects_) ids.push_back(object.id);
  return ids;
}

void CollisionWorld::setOctree(std::shared_ptr<const octomap::OcTree> octree) {
  if (!octree) {
    octree_.reset();
    return;
  }
  auto geometry = std::make_shared<fcl::OcTreed>(octree);
  octree_ = geometry;
  octree_part_ = makePart(geometry, Eigen::Isometry3d::Identity());
}

void CollisionWorld::attachBox(const Box& box_in_tool) {
  checkBox(box_in_tool);
  auto geometry = std::make_shared<fcl::Boxd>(box_in_tool.size_m.x(), box_in_tool.size_m.y(),
                                              box_in_tool.size_m.z());
  attached_ = makePart(geometry, box_in_tool.pose);
  attached_box_ = box_in_tool;
}

void CollisionWorld::detach() {
  attached_.reset();
  attached_box_ = Box();
}

bool CollisionWorld::collide(const Part& a, const Eigen::Isometry3d& frame_a, const Part& b,
                             const Eigen::Isometry3d& frame_b) {
  const Eigen::Isometry3d pose_a = frame_a * a.origin;
  const Eigen::Isometry3d pose_b = frame_b * b.origin;
  const double distance = (pose_a * a.centre - pose_b * b.centre).norm();
  if (distance > a.radius + b.radius) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(a.geometry.get(), toFcl(pose_a), b.geometry.get(), toFcl(pose_b), request, result);
  return result.isCollision();
}

std::string CollisionWorld::check(const JointValues& q) const {
  const auto& links = model_->links();
  std::vector<Eigen::Isometry3d> poses;
  model_->linkPoses(q, gripper_opening_m_, poses);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  auto linkHits = [&](int link, const Part& other, const Eigen::Isometry3d& frame) {
    for (const Part& part : link_parts_[link]) {
      if (collide(part, poses[link], other, frame)) return true;
    }
    return false;
  };
  for (const auto& [a, b] : self_pairs_) {
    for (const Part& part : link_parts_[a]) {
      if (linkHits(b, part, poses[a])) return links[a].name + " with " + links[b].name;
    }
  }
  const Eigen::Isometry3d tool = poses[model_->tipIndex()];
  if (attached_) {
    for (int link : attached_checked_links_) {
      if (linkHits(link, *attached_, tool)) return "held block with " + links[link].name;
    }
  }
  for (int link : moving_links_) {
    for (const Object& object : objects_) {
      if (linkHits(link, object.part, identity)) return links[link].name + " with " + object.id;
    }
    if (octree_ && linkHits(link, octree_part_, identity)) {
      return links[link].name + " with the octree map";
    }
  }
  if (attached_) {
    for (const Object& object : objects_) {
      if (collide(*attached_, tool, object.part, identity)) return "held block with " + object.id;
    }
    if (octree_ && collide(*attached_, tool, octree_part_, identity)) {
      return "held block with the octree map";
    }
  }
  return "";
}

bool CollisionWorld::isValid(const JointValues& q) const {
  return model_->withinLimits(q) && check(q).empty();
}

std::string CollisionWorld::firstContact(const JointValues& q) const {
  if (!model_->withinLimits(q)) return "joint limits exceeded";
  return check(q);
}

bool CollisionWorld::isMotionValid(const JointValues& a, const JointValues& b,
                                   double resolution_rad) const {
  double longest = 0.0;
  for (int i = 0; i < kArmDof; ++i) longest = std::max(longest, std::abs(b[i] - a[i]));
  const int steps = std::max(1, static_cast<int>(std::ceil(longest / resolution_rad)));
  for (int s = 1; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    JointValues q;
    for (int i = 0; i < kArmDof; ++i) q[i] = a[i] + t * (b[i] - a[i]);
    if (!isValid(q)) return false;
  }
  return true;
}

}  // namespace shoring_arm
