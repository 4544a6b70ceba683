// Private parameters of a fixed type that refuse a value of another type instead of quietly
// taking the default: ros::NodeHandle::param<std::string>("echo", "first") returns "first" for
// `echo: 2`, and param("simulate", false) returns false for `simulate: "true"`. Header-only,
// like rosout_log.h, so that the library stays free of ROS.
#pragma once

#include <ros/node_handle.h>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace shoring_common {

template <class T>
const char* paramTypeName() {
  if (std::is_same<T, std::string>::value) return "a text";
  if (std::is_same<T, bool>::value) return "true or false";
  if (std::is_same<T, int>::value) return "an integer";
  if (std::is_same<T, std::vector<std::string>>::value) return "a list of texts";
  return "a number";
}

// The parameter `name` of `pnh`, or `fallback` when it is not set; std::invalid_argument
// naming the resolved parameter when it is set to a value of another type.
template <class T>
T typedParam(const ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  T value = fallback;
  if (pnh.hasParam(name) && !pnh.getParam(name, value)) {
    throw std::invalid_argument(pnh.resolveName(name) + " must be " + paramTypeName<T>());
  }
  return value;
}

// The string-literal default ("first") is a std::string parameter, not a bool one.
inline std::string typedParam(const ros::NodeHandle& pnh, const std::string& name,
                              const char* fallback) {
  return typedParam<std::string>(pnh, name, std::string(fallback));
}

}  // namespace shoring_common
