#include "shoring_arm/ros/parameters.h"

#include <ros/package.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "shoring_common/ros_param.h"

namespace shoring_arm::ros_parameters {

std::string robotDescription(ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
  std::string urdf;
  if (nh.getParam("robot_description", urdf) && !urdf.empty()) return urdf;
  const std::string package = ros::package::getPath("shoring_description");
  std::string path = package.empty() ? "" : package + "/urdf/shoring_robot.urdf";
  // a path of the wrong type is an error, not the package's URDF in its place
  if (private_nh.hasParam("urdf_path") && !private_nh.getParam("urdf_path", path)) {
    throw InputError("~urdf_path must be a file path");
  }
  std::error_code code;
  std::ifstream file(path);
  if (!file || !std::filesystem::is_regular_file(path, code)) {
    throw InputError("no robot_description parameter and cannot read the URDF '" + path +
                     "' (missing or not a regular file)");
  }
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// ~name, checked by shoring_common's reader (a text, NaN, an infinity or a number out of
// [low, high] named with its range), as the InputError the node stops on.
double number(const ros::NodeHandle& nh, const std::string& name, double fallback, double low,
              double high) {
  try {
    return shoring_common::numberParam(nh, name, fallback, low, high);
  } catch (const std::invalid_argument& error) {
    throw InputError(error.what());
  }
}

std::vector<std::string> unknownParameters(const ros::NodeHandle& nh,
                                           const std::set<std::string>& known) {
  std::vector<std::string> names, unknown;
  ros::param::getParamNames(names);
  const std::string prefix = nh.getNamespace() + "/";
  for (const std::string& name : names) {
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string key = name.substr(prefix.size());
    if (!known.count(key.substr(0, key.find('/')))) unknown.push_back("~" + key);
  }
  return unknown;
}

std::string text(const ros::NodeHandle& nh, const std::string& name, const std::string& fallback) {
  std::string value = fallback;
  if (nh.hasParam(name) && !nh.getParam(name, value)) {
    throw InputError("~" + name + " must be a string");
  }
  if (value.empty()) throw InputError("~" + name + " is empty");
  return value;
}

// ~named_configurations: a dict name -> six joint positions. Without it, the package's
// config/arm_planner.yaml (where they are defined), also put on the parameter server for the
// other nodes that read them.
NamedConfigurations namedConfigurations(ros::NodeHandle& nh, const RobotModel& model) {
  XmlRpc::XmlRpcValue given;
  if (!nh.getParam("named_configurations", given)) {
    const std::string package = ros::package::getPath("shoring_arm");
    const NamedConfigurations named =
        readNamedConfigurationsFile(package + "/config/arm_planner.yaml", model);
    for (const auto& [name, q] : named) {
      nh.setParam("named_configurations/" + name, std::vector<double>(q.begin(), q.end()));
    }
    return named;
  }
  if (given.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    throw InputError("~named_configurations must map names to six joint positions");
  }
  NamedConfigurations named;
  for (auto& [name, value] : given) {
    const std::string where = "~named_configurations/" + name;
    std::vector<double> q;
    if (value.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      for (int i = 0; i < value.size(); ++i) {
        XmlRpc::XmlRpcValue& entry = value[i];
        if (entry.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
          q.push_back(static_cast<double>(entry));
        } else if (entry.getType() == XmlRpc::XmlRpcValue::TypeInt) {
          q.push_back(static_cast<int>(entry));
        } else {
          throw InputError(where + "[" + std::to_string(i) + "] is not a number");
        }
      }
    }
    named[name] = checkNamedConfiguration(where, q, model);
  }
  return named;
}

}  // namespace shoring_arm::ros_parameters
