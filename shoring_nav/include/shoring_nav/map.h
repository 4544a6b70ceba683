// Occupancy maps in map_server's format: a YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh, mode) and a PGM image (P5 binary or P2 ASCII, 8 or 16 bit).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace shoring_nav {

// A malformed or unreadable map. what() names the file and, where there is one, the key.
class MapError : public std::runtime_error {
 public:
  MapError(const std::string& file, const std::string& key, const std::string& problem);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

enum class MapMode { kTrinary, kScale, kRaw };

// Limits checked before anything is allocated: the cells of one grid (a PGM header, a
// resampled map, a costmap), the map description's size, resolution and origin.
constexpr std::size_t kMaxMapCells = 25'000'000;  // 5000 x 5000
constexpr std::uintmax_t kMaxMapYamlBytes = 1 << 20;
constexpr double kMinResolutionM = 1e-3;
constexpr double kMaxResolutionM = 100.0;
constexpr double kMaxOriginM = 1e6;

// The map in nav_msgs/OccupancyGrid's convention: row 0 is the bottom row (lowest y), values
// 0..100 occupancy probability in percent, -1 unknown (raw mode: the pixel value 0..255 stored
// as it is, so values above 127 read back negative through int8, exactly as map_server does).
struct OccupancyMap {
  unsigned width = 0;
  unsigned height = 0;
  double resolution_m = 0.0;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;
  std::vector<int8_t> data;  // width * height, index = y * width + x

  int8_t at(unsigned x, unsigned y) const { return data[y * width + x]; }
};

struct MapMetadata {
  std::string image_path;  // resolved against the YAML file's directory
  double resolution_m = 0.0;
  double origin[3] = {0.0, 0.0, 0.0};
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

// A grayscale image, rows top to bottom as stored in the file, pixels scaled to 0..255.
struct GrayImage {
  unsigned width = 0;
  unsigned height = 0;
  std::vector<uint8_t> pixels;
};

// Parses the YAML description; throws MapError naming the file and the key (unknown and
// duplicate keys with their line; a resolution or origin that is not finite or out of range;
// a path that is not a regular file).
MapMetadata loadMapMetadata(const std::string& yaml_path);
// Reads a PGM (P5 or P2); throws MapError naming the file (its header is checked against
// kMaxMapCells and the file's size before the pixels are allocated).
GrayImage readPgm(const std::string& path);
// Converts an image to an occupancy map with map_server's thresholds and modes.
OccupancyMap imageToMap(const GrayImage& image, const MapMetadata& meta);
// loadMapMetadata + readPgm + imageToMap.
OccupancyMap loadMap(const std::string& yaml_path);
// A grid from elsewhere (a map topic): std::invalid_argument naming the fault when its
// data does not hold width x height cells, it has more than kMaxMapCells, or its resolution
// or origin is not finite and in range.
void checkMap(const OccupancyMap& map);
// Nearest-neighbour resampling to another resolution (e.g. 0.1 m -> 0.05 m), same extent;
// std::invalid_argument for a resolution out of range or a grid over kMaxMapCells.
OccupancyMap resampleMap(const OccupancyMap& map, double resolution_m);

}  // namespace shoring_nav
