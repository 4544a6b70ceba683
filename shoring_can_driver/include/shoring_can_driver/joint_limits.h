// Joint limits are enforced twice: the bus configuration's limits are checked against the
// URDF's before a driver starts (here), and every set-point is clamped to the configuration's
// before it goes on the bus (Cia402Drive::setTarget).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "shoring_can_driver/bus_config.h"

namespace shoring_can_driver {

// For each drive of the configuration, the URDF joints it moves (the arm: its own name; a
// base drive: the wheels of its side).
using DriveJoints = std::map<std::string, std::vector<std::string>>;

// Throws ConfigError naming the drive, the joint and the limit when a drive moves a joint the
// URDF does not have, or its position or velocity limits are wider than the URDF joint's
// (a revolute or prismatic joint's lower/upper, any joint's velocity when it is given). A
// continuous joint has no position limit. `urdf_source` names the URDF in messages.
void checkLimitsAgainstUrdf(const BusConfig& config, const DriveJoints& drive_joints,
                            const std::string& urdf_xml, const std::string& urdf_source);

// Every drive moves the URDF joint of its own name.
DriveJoints sameNameJoints(const BusConfig& config);

}  // namespace shoring_can_driver
