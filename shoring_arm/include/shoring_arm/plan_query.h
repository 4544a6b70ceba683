// The plan_query command line (rosrun shoring_arm plan_query --help): one pick or place query
// from the home configuration, answered as text or as one JSON object.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace shoring_arm {

// Exit codes: 0 a plan was found, 1 no plan (the reason is printed), 2 bad input. The start is
// `home` of the named configurations in `default_config_path` unless --start or --config say.
int planQueryMain(const std::vector<std::string>& args, const std::string& default_urdf_path,
                  const std::string& default_config_path, std::ostream& out, std::ostream& err);

}  // namespace shoring_arm
