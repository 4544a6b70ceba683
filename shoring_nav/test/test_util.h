// Helpers for the gtests: a temporary directory and small synthetic maps.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "shoring_nav/map.h"

namespace shoring_nav_test {

class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/shoring_nav_test_XXXXXX";
    path_ = mkdtemp(pattern);
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  const std::string& path() const { return path_; }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string file = path_ + "/" + name;
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

 private:
  std::string path_;
};

// A free map with the given cells occupied (row 0 = bottom), in OccupancyGrid convention.
inline shoring_nav::OccupancyMap makeMap(unsigned width, unsigned height, double resolution) {
  shoring_nav::OccupancyMap map;
  map.width = width;
  map.height = height;
  map.resolution_m = resolution;
  map.data.assign(std::size_t(width) * height, 0);
  return map;
}

inline void fillRect(shoring_nav::OccupancyMap& map, unsigned x0, unsigned y0, unsigned x1,
                     unsigned y1, int8_t value = 100) {
  for (unsigned y = y0; y < y1; ++y)
    for (unsigned x = x0; x < x1; ++x) map.data[y * map.width + x] = value;
}

}  // namespace shoring_nav_test
