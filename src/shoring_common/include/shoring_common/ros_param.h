// Private parameters of a fixed type that refuse a value of another type instead of quietly
// taking the default: ros::NodeHandle::param<std::string>("echo", "first") returns "first" for
// `echo: 2`, and param("simulate", false) returns false for `simulate: "true"`. Numbers are
// also checked against a range. Header-only, like rosout_log.h, so that the library stays
// free of ROS.
#pragma once

#include <ros/node_handle.h>

#include <charconv>
#include <cmath>
#include <limits>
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

// The shortest text that reads back as `value`: "0.1", "2111.7", "1e+300", "nan" (where
// std::to_string gives "0.100000" and 301 digits).
inline std::string numberText(double value) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

// The parameter `name` of `pnh` as a finite number in [low, high] (an integer parameter is a
// number too), or `fallback` when it is not set; std::invalid_argument naming the resolved
// parameter otherwise: "... must be a number" for a text, "... is nan: give a finite number
// in [0.1, 1000]" for NaN, an infinity or a number out of range.
inline double numberParam(const ros::NodeHandle& pnh, const std::string& name, double fallback,
                          double low, double high) {
  const double value = typedParam<double>(pnh, name, fallback);
  if (!std::isfinite(value) || value < low || value > high) {
    throw std::invalid_argument(pnh.resolveName(name) + " is " + numberText(value) +
                                ": give a finite number in [" + numberText(low) + ", " +
                                numberText(high) + "]");
  }
  return value;
}

// The same for a whole number of type T in [low, high]. Read as a number and refused unless
// whole and in range before it is narrowed: roscpp's getParam(int&) rounds 2111.7 to 2112,
// and a double beyond the int's range is undefined behaviour there. [low, high] lies within T,
// so the value fits.
template <class T>
T integerParam(const ros::NodeHandle& pnh, const std::string& name, T fallback, T low, T high) {
  static_assert(std::is_integral<T>::value && !std::is_same<T, bool>::value,
                "integerParam reads integers; typedParam<bool> reads true or false");
  // Every value of T is exact as a double, so the range check decides what the cast gives.
  static_assert(std::numeric_limits<T>::digits <= std::numeric_limits<double>::digits,
                "integerParam: T is wider than a double's mantissa");
  const double value = typedParam<double>(pnh, name, static_cast<double>(fallback));
  if (!(value >= static_cast<double>(low) && value <= static_cast<double>(high)) ||
      value != std::floor(value)) {
    throw std::invalid_argument(pnh.resolveName(name) + " is " + numberText(value) +
                                ": give an integer in [" + std::to_string(low) + ", " +
                                std::to_string(high) + "]");
  }
  return static_cast<T>(value);
}

}  // namespace shoring_common
