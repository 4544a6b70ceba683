#include "shoring_can_driver/joint_limits.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <sstream>

namespace shoring_can_driver {
namespace {
// Configured limits may differ from the URDF's by rounding only.
constexpr double kSlack = 1e-9;
}  // namespace

DriveJoints sameNameJoints(const BusConfig& config) {
  DriveJoints out;
  for (const auto& d : config.drives) out[d.name] = {d.name};
  return out;
}

void checkLimitsAgainstUrdf(const BusConfig& config, const DriveJoints& drive_joints,
                            const std::string& urdf_xml, const std::string& urdf_source) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw ConfigError(urdf_source + ": not a valid URDF");
  for (const auto& [drive_name, joints] : drive_joints) {
    const DriveConfig* drive = config.find(drive_name);
    if (!drive) {
      throw ConfigError(config.name + ": the bus configuration has no drive '" + drive_name + "'");
    }
    for (const auto& joint_name : joints) {
      const urdf::JointConstSharedPtr joint = model->getJoint(joint_name);
      const std::string at = config.name + ": drive " + drive_name + " (joint " + joint_name + ")";
      if (!joint) throw ConfigError(at + ": " + urdf_source + " has no such joint");
      std::ostringstream text;
      const bool bounded =
          joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::PRISMATIC;
      if (bounded) {
        if (!joint->limits) throw ConfigError(at + ": " + urdf_source + " gives it no <limit>");
        const double lower = joint->limits->lower, upper = joint->limits->upper;
        if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower < upper)) {
          text << at << ": " << urdf_source << " gives it the limits [" << lower << ", " << upper
               << "]";
          throw ConfigError(text.str());
        }
        if (drive->min_position_rad < lower - kSlack || drive->max_position_rad > upper + kSlack) {
          text << at << ": position limits [" << drive->min_position_rad << ", "
               << drive->max_position_rad << "] are wider than " << urdf_source << "'s [" << lower
               << ", " << upper << "]";
          throw ConfigError(text.str());
        }
      } else if (joint->type != urdf::Joint::CONTINUOUS) {
        throw ConfigError(at + ": " + urdf_source + " has it as a fixed, floating or planar joint");
      }
      if (joint->limits && joint->limits->velocity > 0) {
        const double velocity = joint->limits->velocity;
        if (!std::isfinite(velocity)) {
          throw ConfigError(at + ": " + urdf_source + " gives it a non-finite velocity limit");
        }
        if (drive->max_velocity_rad_s > velocity + kSlack) {
          text << at << ": max_velocity_rad_s " << drive->max_velocity_rad_s << " is above "
               << urdf_source << "'s " << velocity;
          throw ConfigError(text.str());
        }
      }
    }
  }
}

}  // namespace shoring_can_driver
