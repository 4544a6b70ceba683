#include "shoring_arm/plan_query.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "shoring_arm/pick_place.h"
#include "shoring_arm/scene.h"

namespace shoring_arm {
namespace {

const char* const kUsage =
    "usage: plan_query (--pick | --place) X Y Z YAW [options]\n"
    "\n"
    "Plans a pick or a place of a block from the home configuration. X Y Z YAW: the block\n"
    "centre in base_link, metres and radians (the gripper points down, fingers across the\n"
    "block). A place holds the block in the gripper.\n"
    "\n"
    "options:\n"
    "  --obstacle-box X Y Z SX SY SZ   axis-aligned obstacle (centre, size; octree), repeatable\n"
    "  --block X Y Z YAW               another block of the tower or heap (exact box), repeatable\n"
    "  --block-size W L H              block size in metres (default 0.10 0.60 0.10)\n"
    "  --start Q1 Q2 Q3 Q4 Q5 Q6       start configuration instead of home (radians)\n"
    "  --planner NAME                  OMPL planner (default RRTConnect)\n"
    "  --timeout S                     planning time limit in seconds (default 1.0)\n"
    "  --urdf PATH                     robot description (default: shoring_description's)\n"
    "  --config PATH                   YAML with named_configurations, home the default start\n"
    "                                  (default: shoring_arm's config/arm_planner.yaml)\n"
    "  --json                          print one JSON object\n"
    "exit status: 0 planned, 1 no plan, 2 bad input\n";

class ArgError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Query {
  bool pick = true;
  bool have_operation = false;
  double x = 0, y = 0, z = 0, yaw = 0;
  std::vector<Box> obstacles, blocks;
  Eigen::Vector3d block_size{0.10, 0.60, 0.10};
  std::optional<JointValues> start;  // default: "home" of the configuration file
  std::string config;
  std::string planner = "RRTConnect";
  double timeout_s = 1.0;
  std::string urdf;
  bool json = false;
};

// A number of an option, finite and at most `limit` in magnitude (a block 1e300 m away is a
// typo, not a query).
double number(const std::vector<std::string>& args, size_t& i, const std::string& option,
              double limit = std::numeric_limits<double>::max()) {
  if (i + 1 >= args.size()) throw ArgError(option + " needs more numbers");
  const std::string& text = args[++i];
  size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value)) {
    throw ArgError(option + ": '" + text + "' is not a number");
  }
  if (std::abs(value) > limit) {
    std::ostringstream message;
    message << option << ": '" << text << "' is beyond +-" << limit;
    throw ArgError(message.str());
  }
  return value;
}

// Far beyond the arm's reach (about 1 m) and its joints' range, yet no typo passes them.
constexpr double kMaxReachM = 100.0;
constexpr double kMaxAngleRad = 100.0;

Query parse(const std::vector<std::string>& args, const std::string& default_urdf,
            const std::string& default_config) {
  Query query;
  query.urdf = default_urdf;
  query.config = default_config;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--pick" || arg == "--place") {
      if (query.have_operation) throw ArgError("give one of --pick and --place, once");
      query.have_operation = true;
      query.pick = arg == "--pick";
      query.x = number(args, i, arg, kMaxReachM);
      query.y = number(args, i, arg, kMaxReachM);
      query.z = number(args, i, arg, kMaxReachM);
      query.yaw = number(args, i, arg, kMaxAngleRad);
    } else if (arg == "--obstacle-box") {
      Box box;
      box.id = "obstacle_" + std::to_string(query.obstacles.size() + 1);
      for (int k = 0; k < 3; ++k) box.pose.translation()[k] = number(args, i, arg);
      for (int k = 0; k < 3; ++k) box.size_m[k] = number(args, i, arg);
      if (!(box.size_m.minCoeff() > 0.0)) throw ArgError("--obstacle-box: sizes must be > 0");
      query.obstacles.push_back(box);
    } else if (arg == "--block") {
      Box box;
      box.id = "block_" + std::to_string(query.blocks.size() + 1);
      for (int k = 0; k < 3; ++k) box.pose.translation()[k] = number(args, i, arg, kMaxReachM);
      box.pose.rotate(
          Eigen::AngleAxisd(number(args, i, arg, kMaxAngleRad), Eigen::Vector3d::UnitZ()));
      query.blocks.push_back(box);
    } else if (arg == "--block-size") {
      for (int k = 0; k < 3; ++k) query.block_size[k] = number(args, i, arg, kMaxReachM);
      if (!(query.block_size.minCoeff() > 0.0)) throw ArgError("--block-size: sizes must be > 0");
    } else if (arg == "--start") {
      JointValues start;
      for (int k = 0; k < kArmDof; ++k) start[k] = number(args, i, arg, kMaxAngleRad);
      query.start = start;
    } else if (arg == "--planner") {
      if (i + 1 >= args.size()) throw ArgError("--planner needs a name");
      query.planner = args[++i];
    } else if (arg == "--timeout") {
      query.timeout_s = number(args, i, arg);
      if (!(query.timeout_s > 0.0 && query.timeout_s <= 600.0)) {
        throw ArgError("--timeout must be in (0, 600] s");
      }
    } else if (arg == "--urdf") {
      if (i + 1 >= args.size()) throw ArgError("--urdf needs a path");
      query.urdf = args[++i];
    } else if (arg == "--config") {
      if (i + 1 >= args.size()) throw ArgError("--config needs a path");
      query.config = args[++i];
    } else if (arg == "--json") {
      query.json = true;
    } else {
      throw ArgError("unknown argument '" + arg + "'");
    }
  }
  if (!query.have_operation) throw ArgError("give --pick X Y Z YAW or --place X Y Z YAW");
  for (Box& block : query.blocks) block.size_m = query.block_size;
  return query;
}

std::string jsonString(const std::string& text) {
  std::ostringstream out;
  out << '"';
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out << '\\' << c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(c)
          << std::dec;
    } else {
      out << c;
    }
  }
  out << '"';
  return out.str();
}

void printJson(std::ostream& out, const Query& query, const PickPlaceResult& result) {
  out << std::setprecision(6) << "{\"success\": " << (result.success ? "true" : "false")
      << ", \"reason\": " << jsonString(result.success ? "" : failureName(result.failure))
      << ", \"message\": " << jsonString(result.message)
      << ", \"operation\": " << jsonString(query.pick ? "pick" : "place")
      << ", \"planner\": " << jsonString(query.planner)
      << ", \"seconds\": " << result.planning_time_s
      << ", \"waypoints\": " << result.waypointCount() << ", \"duration_s\": " << result.durationS()
      << ", \"segments\": [";
  for (size_t s = 0; s < result.segments.size(); ++s) {
    const auto& segment = result.segments[s];
    out << (s ? ", " : "") << "{\"name\": " << jsonString(segment.name)
        << ", \"waypoints\": " << segment.path.size() << ", \"duration_s\": "
        << (segment.trajectory.empty() ? 0.0 : segment.trajectory.back().time_s)
        << ", \"gripper_width_m\": " << segment.gripper_width_m << "}";
  }
  out << "]}\n";
}

void printText(std::ostream& out, const Query& query, const PickPlaceResult& result) {
  out << (query.pick ? "pick" : "place") << ": "
      << (result.success ? "planned" : std::string("no plan (") + failureName(result.failure) + ")")
      << " in " << result.planning_time_s * 1000.0 << " ms with " << query.planner << "\n";
  if (!result.success) {
    out << "  " << result.message << "\n";
    return;
  }
  for (const auto& segment : result.segments) {
    out << "  " << segment.name << ": " << segment.path.size() << " waypoints, "
        << (segment.trajectory.empty() ? 0.0 : segment.trajectory.back().time_s)
        << " s, then gripper " << segment.gripper_width_m * 1000.0 << " mm\n";
  }
}

}  // namespace

int planQueryMain(const std::vector<std::string>& args, const std::string& default_urdf_path,
                  const std::string& default_config_path, std::ostream& out, std::ostream& err) {
  for (const auto& arg : args) {
    if (arg == "--help" || arg == "-h") {
      out << kUsage;
      return 0;
    }
  }
  Query query;
  try {
    query = parse(args, default_urdf_path, default_config_path);
  } catch (const ArgError& error) {
    err << "plan_query: " << error.what() << "\n" << kUsage;
    return 2;
  }
  std::shared_ptr<const RobotModel> model;
  Arm arm;
  try {
    model = RobotModel::fromUrdfFile(query.urdf);
    arm.model = model;
    arm.kinematics = std::make_shared<ArmKinematics>(model);
    arm.robot_world = std::make_shared<CollisionWorld>(model);
    if (!query.start) query.start = readNamedConfigurationsFile(query.config, *model).at("home");
  } catch (const std::out_of_range&) {
    err << "plan_query: " << query.config << " names no configuration 'home'\n";
    return 2;
  } catch (const InputError& error) {
    err << "plan_query: " << error.what() << "\n";
    return 2;
  }
  SceneDescription scene;
  scene.blocks = query.blocks;
  scene.obstacles = query.obstacles;
  Box block;
  block.id = "block";
  block.pose.translation() = Eigen::Vector3d(query.x, query.y, query.z);
  block.pose.rotate(Eigen::AngleAxisd(query.yaw, Eigen::Vector3d::UnitZ()));
  block.size_m = query.block_size;
  PickPlaceOptions options;
  options.planner.planner = query.planner;
  options.planner.timeout_s = query.timeout_s;
  PickPlacePlanner planner(arm.kinematics, options);
  PickPlaceResult result;
  try {
    if (query.pick) scene.blocks.push_back(block);
    const CollisionWorld world = buildWorld(arm, scene);
    result = query.pick ? planner.planPick(world, *query.start, block)
                        : planner.planPlace(world, *query.start, block);
  } catch (const InputError& error) {
    err << "plan_query: " << error.what() << "\n";
    return 2;
  }
  if (query.json) {
    printJson(out, query, result);
  } else {
    printText(out, query, result);
  }
  if (!out.flush()) {  // `plan_query ... >&-`: the result is lost, and that is no success
    err << "plan_query: cannot write the result: standard output is closed\n";
    return 2;
  }
  if (result.success) return 0;
  return result.failure == Failure::kInvalidInput ? 2 : 1;
}

}  // namespace shoring_arm
