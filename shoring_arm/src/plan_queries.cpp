#include "shoring_arm/plan_queries.h"

#include <fstream>
#include <sstream>

#include "shoring_arm/pick_place.h"
#include "shoring_arm/scene.h"

namespace shoring_arm {
namespace {

const char* const kUsage =
    "usage: plan_queries QUERY_FILE [--planner NAME] [--timeout S] [--no-direct] [--urdf PATH]\n"
    "Runs every query of the file (format: include/shoring_arm/plan_queries.h) and prints\n"
    "one line per query: ID success reason seconds waypoints. --no-direct: always plan the\n"
    "transfer with OMPL, without trying the straight joint-space motion first.\n";

struct Record {
  std::string id;
  bool pick = true;
  Box block;
  JointValues start{};
  SceneDescription scene;
};

Box readBox(std::istringstream& in, const std::string& id, int line) {
  double x, y, z, yaw;
  Box box;
  box.id = id;
  if (!(in >> x >> y >> z >> yaw >> box.size_m.x() >> box.size_m.y() >> box.size_m.z())) {
    throw InputError("line " + std::to_string(line) + ": a box needs X Y Z YAW SX SY SZ");
  }
  box.pose.translation() = Eigen::Vector3d(x, y, z);
  box.pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return box;
}

std::vector<Record> readQueries(std::istream& in) {
  std::vector<Record> records;
  std::string text;
  Record current;
  bool open = false;
  Eigen::Vector3d size(0.10, 0.60, 0.10);
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream words(text);
    std::string kind;
    if (!(words >> kind) || kind[0] == '#') continue;
    if (kind == "size") {
      if (!(words >> size.x() >> size.y() >> size.z())) {
        throw InputError("line " + std::to_string(line) + ": size needs SX SY SZ");
      }
    } else if (kind == "query") {
      if (open) throw InputError("line " + std::to_string(line) + ": query before end");
      current = Record();
      std::string operation;
      double x, y, z, yaw;
      if (!(words >> current.id >> operation >> x >> y >> z >> yaw) ||
          (operation != "pick" && operation != "place")) {
        throw InputError("line " + std::to_string(line) +
                         ": query needs ID pick|place X Y Z YAW Q1..Q6");
      }
      for (double& q : current.start) {
        if (!(words >> q)) throw InputError("line " + std::to_string(line) + ": six start joints");
      }
      current.pick = operation == "pick";
      current.block.id = "target";
      current.block.size_m = size;
      current.block.pose.translation() = Eigen::Vector3d(x, y, z);
      current.block.pose.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      open = true;
    } else if (kind == "block" || kind == "obstacle") {
      if (!open)
        throw InputError("line " + std::to_string(line) + ": " + kind + " outside a query");
      auto& list = kind == "block" ? current.scene.blocks : current.scene.obstacles;
      list.push_back(readBox(words, kind + "_" + std::to_string(list.size() + 1), line));
    } else if (kind == "end") {
      if (!open) throw InputError("line " + std::to_string(line) + ": end without query");
      records.push_back(current);
      open = false;
    } else {
      throw InputError("line " + std::to_string(line) + ": unknown record '" + kind + "'");
    }
  }
  if (open) throw InputError("the last query has no end");
  return records;
}

}  // namespace

int planQueriesMain(const std::vector<std::string>& args, const std::string& default_urdf_path,
                    std::ostream& out, std::ostream& err) {
  std::string path, urdf = default_urdf_path;
  PickPlaceOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      out << kUsage;
      return 0;
    }
    const bool has_value = i + 1 < args.size();
    if (arg == "--planner" && has_value) {
      options.planner.planner = args[++i];
    } else if (arg == "--timeout" && has_value) {
      options.planner.timeout_s = std::atof(args[++i].c_str());
    } else if (arg == "--no-direct") {
      options.planner.try_direct = false;
    } else if (arg == "--urdf" && has_value) {
      urdf = args[++i];
    } else if (path.empty() && arg.rfind("--", 0) != 0) {
      path = arg;
    } else {
      err << "plan_queries: bad argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }
  if (path.empty()) {
    err << "plan_queries: no query file\n" << kUsage;
    return 2;
  }
  try {
    std::ifstream file(path);
    if (!file) throw InputError("cannot read the query file '" + path + "'");
    const std::vector<Record> records = readQueries(file);
    std::ifstream urdf_file(urdf);
    if (!urdf_file) throw InputError("cannot read the URDF file '" + urdf + "'");
    std::stringstream urdf_text;
    urdf_text << urdf_file.rdbuf();
    const Arm arm = loadArm(urdf_text.str());
    const PickPlacePlanner planner(arm.kinematics, options);
    for (const Record& record : records) {
      SceneDescription scene = record.scene;
      if (record.pick) scene.blocks.push_back(record.block);
      const CollisionWorld world = buildWorld(arm, scene);
      const PickPlaceResult result = record.pick
                                         ? planner.planPick(world, record.start, record.block)
                                         : planner.planPlace(world, record.start, record.block);
      out << record.id << ' ' << (result.success ? 1 : 0) << ' '
          << (result.success ? "ok" : failureName(result.failure)) << ' ' << result.planning_time_s
          << ' ' << result.waypointCount() << '\n';
      if (result.failure == Failure::kInvalidInput) {
        err << "plan_queries: " << record.id << ": " << result.message << "\n";
        return 2;
      }
    }
  } catch (const InputError& error) {
    err << "plan_queries: " << error.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace shoring_arm
