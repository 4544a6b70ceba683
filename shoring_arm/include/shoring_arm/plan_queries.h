// The plan_queries tool (rosrun shoring_arm plan_queries --help): many pick/place queries from
// a text file, one result line each; used by bench/arm_planning.
//
// Query file, one record per query (metres, radians, base_link):
//   query ID pick|place X Y Z YAW Q1 Q2 Q3 Q4 Q5 Q6   block centre and start configuration
//   block X Y Z YAW SX SY SZ                           another block (exact box), any number
//   obstacle X Y Z YAW SX SY SZ                        an obstacle (octree), any number
//   end
// The target block has the size of the first "size SX SY SZ" line (default 0.10 0.60 0.10).
// Output, one line per query: ID success reason seconds waypoints. Options: --planner NAME,
// --timeout S, --no-direct (always plan with OMPL), --urdf PATH.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace shoring_arm {

int planQueriesMain(const std::vector<std::string>& args, const std::string& default_urdf_path,
                    std::ostream& out, std::ostream& err);

}  // namespace shoring_arm
