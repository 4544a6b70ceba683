#include "shoring_nav/map.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace shoring_nav {

MapError::MapError(const std::string& file, const std::string& key, const std::string& problem)
    : std::runtime_error(file + (key.empty() ? "" : ": key '" + key + "'") + ": " + problem),
      file_(file),
      key_(key) {}

namespace {

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

const YAML::Node requireKey(const YAML::Node& doc, const std::string& file, const char* key) {
  const YAML::Node node = doc[key];
  if (!node) throw MapError(file, key, "missing");
  return node;
}

double readDouble(const YAML::Node& node, const std::string& file, const std::string& key) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw MapError(file, key, "is not a number");
  }
}

double readThreshold(const YAML::Node& doc, const std::string& file, const char* key) {
  const double value = readDouble(requireKey(doc, file, key), file, key);
  if (!(value >= 0.0 && value <= 1.0)) throw MapError(file, key, "must lie in [0, 1]");
  return value;
}

// A path that must be an existing regular file of at most max_bytes; returns its size.
std::uintmax_t checkedFileSize(const std::string& path, std::uintmax_t max_bytes,
                               const char* what) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw MapError(path, "", std::string("cannot open the ") + what + ": it does not exist");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw MapError(path, "", std::string("cannot open the ") + what + ": it is not a regular file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw MapError(path, "", std::string("cannot read the size of the ") + what);
  if (size > max_bytes) {
    throw MapError(path, "",
                   std::string("the ") + what + " has " + std::to_string(size) +
                       " bytes, more than " + std::to_string(max_bytes));
  }
  return size;
}

// Every key of the map description known, each once.
void checkMapKeys(const YAML::Node& doc, const std::string& file) {
  static const std::set<std::string> known = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  std::map<std::string, int> seen;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!it->first.IsScalar()) throw MapError(file, "", "a key is not a plain name");
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const auto [previous, fresh] = seen.emplace(key, line);
    if (!fresh) {
      throw MapError(file, key,
                     "given twice (lines " + std::to_string(previous->second) + " and " +
                         std::to_string(line) + ")");
    }
    if (!known.count(key)) {
      throw MapError(file, key,
                     "unknown (line " + std::to_string(line) +
                         "; known: image, resolution, origin, negate, occupied_thresh, "
                         "free_thresh, mode)");
    }
  }
}

}  // namespace

MapMetadata loadMapMetadata(const std::string& yaml_path) {
  checkedFileSize(yaml_path, kMaxMapYamlBytes, "map description");
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw MapError(yaml_path, "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw MapError(yaml_path, "", std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap()) throw MapError(yaml_path, "", "not a YAML mapping");
  checkMapKeys(doc, yaml_path);

  MapMetadata meta;
  std::string image;
  try {
    image = requireKey(doc, yaml_path, "image").as<std::string>();
  } catch (const YAML::Exception&) {
    throw MapError(yaml_path, "image", "is not a string");
  }
  if (image.empty()) throw MapError(yaml_path, "image", "is empty");
  meta.image_path = image[0] == '/' ? image : directoryOf(yaml_path) + "/" + image;

  meta.resolution_m = readDouble(requireKey(doc, yaml_path, "resolution"), yaml_path, "resolution");
  if (!(meta.resolution_m >= kMinResolutionM && meta.resolution_m <= kMaxResolutionM)) {
    std::ostringstream text;
    text << "is " << meta.resolution_m
         << ": must be a positive, finite number of metres per pixel in [" << kMinResolutionM
         << ", " << kMaxResolutionM << "]";
    throw MapError(yaml_path, "resolution", text.str());
  }

  const YAML::Node origin = requireKey(doc, yaml_path, "origin");
  if (!origin.IsSequence() || origin.size() != 3) {
    throw MapError(yaml_path, "origin", "must be a list [x, y, yaw]");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    meta.origin[i] = readDouble(origin[i], yaml_path, "origin");
    const double limit = i < 2 ? kMaxOriginM : 100.0;
    if (!(std::abs(meta.origin[i]) <= limit)) {
      std::ostringstream text;
      text << (i == 0   ? "x"
               : i == 1 ? "y"
                        : "yaw")
           << " is " << meta.origin[i] << ": must be finite, at most " << limit
           << (i < 2 ? " m" : " rad") << " in size";
      throw MapError(yaml_path, "origin", text.str());
    }
  }

  const YAML::Node negate = requireKey(doc, yaml_path, "negate");
  try {
    meta.negate = negate.as<int>() != 0;
  } catch (const YAML::Exception&) {
    try {
      meta.negate = negate.as<bool>();
    } catch (const YAML::Exception&) {
      throw MapError(yaml_path, "negate", "must be 0 or 1");
    }
  }
  meta.occupied_thresh = readThreshold(doc, yaml_path, "occupied_thresh");
  meta.free_thresh = readThreshold(doc, yaml_path, "free_thresh");
  if (meta.free_thresh > meta.occupied_thresh) {
    throw MapError(yaml_path, "free_thresh", "is larger than occupied_thresh");
  }

  if (const YAML::Node mode = doc["mode"]) {
    std::string name;
    try {
      name = mode.as<std::string>();
    } catch (const YAML::Exception&) {
      throw MapError(yaml_path, "mode", "is not a string");
    }
    if (name == "trinary") {
      meta.mode = MapMode::kTrinary;
    } else if (name == "scale") {
      meta.mode = MapMode::kScale;
    } else if (name == "raw") {
      meta.mode = MapMode::kRaw;
    } else {
      throw MapError(yaml_path, "mode", "'" + name + "' is none of trinary, scale, raw");
    }
  }
  return meta;
}

namespace {

// Reads the next header token of a PGM, skipping whitespace and '#' comments.
std::string nextToken(std::istream& in) {
  std::string token;
  int c;
  while ((c = in.get()) != EOF) {
    if (c == '#') {
      while ((c = in.get()) != EOF && c != '\n') {
      }
      if (!token.empty()) break;
      continue;
    }
    if (std::isspace(c)) {
      if (!token.empty()) break;
      continue;
    }
    token.push_back(static_cast<char>(c));
  }
  return token;
}

unsigned parseHeaderNumber(std::istream& in, const std::string& path, const char* what) {
  const std::string token = nextToken(in);
  std::size_t used = 0;
  unsigned long value = 0;
  try {
    value = std::stoul(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (token.empty() || used != token.size() || value == 0 || value > 100000) {
    throw MapError(path, "", std::string("bad PGM header: ") + what + " '" + token + "'");
  }
  return static_cast<unsigned>(value);
}

}  // namespace

GrayImage readPgm(const std::string& path) {
  const std::uintmax_t file_bytes =
      checkedFileSize(path, std::numeric_limits<std::uintmax_t>::max(), "image");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path, "", "cannot open the image");
  const std::string magic = nextToken(in);
  if (magic != "P5" && magic != "P2") {
    throw MapError(path, "",
                   "not a PGM image (magic '" + magic.substr(0, 8) +
                       "', expected P5 or P2; PNG and other formats are not read)");
  }
  GrayImage image;
  image.width = parseHeaderNumber(in, path, "width");
  image.height = parseHeaderNumber(in, path, "height");
  const unsigned maxval = parseHeaderNumber(in, path, "maxval");
  if (maxval > 65535) throw MapError(path, "", "bad PGM header: maxval above 65535");
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
  // The header is checked against the cell limit and the file's size before any allocation.
  if (count > kMaxMapCells) {
    std::ostringstream msg;
    msg << "PGM header claims " << image.width << " x " << image.height << " = " << count
        << " pixels, more than the limit of " << kMaxMapCells;
    throw MapError(path, "", msg.str());
  }
  const std::streamoff header_end = in.tellg();
  const std::uintmax_t data_bytes =
      header_end < 0 ? 0 : file_bytes - std::min<std::uintmax_t>(file_bytes, header_end);
  const std::uintmax_t needed = magic == "P5" ? count * (maxval > 255 ? 2 : 1) : 2 * count - 1;
  if (data_bytes < needed) {
    std::ostringstream msg;
    msg << "truncated " << magic << " PGM: the header claims " << image.width << " x "
        << image.height << " pixels (" << needed << " bytes at least), the file holds "
        << data_bytes << " bytes after it";
    throw MapError(path, "", msg.str());
  }
  image.pixels.resize(count);
  auto scale = [maxval](unsigned v) {
    return static_cast<uint8_t>(std::lround(255.0 * std::min(v, maxval) / maxval));
  };
  if (magic == "P5") {
    const std::size_t bytes_per_pixel = maxval > 255 ? 2 : 1;
    std::vector<unsigned char> raw(count * bytes_per_pixel);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<std::size_t>(in.gcount()) != raw.size()) {
      std::ostringstream msg;
      msg << "truncated PGM: " << in.gcount() << " of " << raw.size() << " pixel bytes";
      throw MapError(path, "", msg.str());
    }
    for (std::size_t i = 0; i < count; ++i) {
      const unsigned v = bytes_per_pixel == 2 ? (raw[2 * i] << 8) | raw[2 * i + 1] : raw[i];
      image.pixels[i] = scale(v);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      long v = -1;
      if (!(in >> v) || v < 0) {
        std::ostringstream msg;
        msg << "truncated or bad P2 PGM at pixel " << i << " of " << count;
        throw MapError(path, "", msg.str());
      }
      image.pixels[i] = scale(static_cast<unsigned>(v));
    }
  }
  return image;
}

OccupancyMap imageToMap(const GrayImage& image, const MapMetadata& meta) {
  OccupancyMap map;
  map.width = image.width;
  map.height = image.height;
  map.resolution_m = meta.resolution_m;
  map.origin_x_m = meta.origin[0];
  map.origin_y_m = meta.origin[1];
  map.origin_yaw_rad = meta.origin[2];
  map.data.assign(static_cast<std::size_t>(map.width) * map.height, -1);
  for (unsigned row = 0; row < image.height; ++row) {
    // Image row 0 is the top of the picture; grid row 0 is the bottom (lowest y).
    const unsigned y = image.height - 1 - row;
    for (unsigned x = 0; x < image.width; ++x) {
      int pixel = image.pixels[row * image.width + x];
      int8_t value;
      if (meta.mode == MapMode::kRaw) {
        value = static_cast<int8_t>(pixel);
      } else {
        if (meta.negate) pixel = 255 - pixel;
        const double occ = (255.0 - pixel) / 255.0;
        if (occ > meta.occupied_thresh) {
          value = 100;
        } else if (occ < meta.free_thresh) {
          value = 0;
        } else if (meta.mode == MapMode::kTrinary) {
          value = -1;
        } else {
          const double ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
          value = static_cast<int8_t>(1 + 98 * ratio);
        }
      }
      map.data[y * map.width + x] = value;
    }
  }
  return map;
}

OccupancyMap loadMap(const std::string& yaml_path) {
  const MapMetadata meta = loadMapMetadata(yaml_path);
  const GrayImage image = readPgm(meta.image_path);
  return imageToMap(image, meta);
}

void checkMap(const OccupancyMap& map) {
  std::ostringstream text;
  const std::size_t cells = static_cast<std::size_t>(map.width) * map.height;
  if (map.width == 0 || map.height == 0 || cells > kMaxMapCells) {
    text << "map of " << map.width << " x " << map.height << " cells (1 to " << kMaxMapCells
         << " cells)";
  } else if (map.data.size() != cells) {
    text << "map of " << map.width << " x " << map.height << " cells has " << map.data.size()
         << " values";
  } else if (!(map.resolution_m >= kMinResolutionM && map.resolution_m <= kMaxResolutionM)) {
    text << "map resolution " << map.resolution_m << " m is not in [" << kMinResolutionM << ", "
         << kMaxResolutionM << "]";
  } else if (!(std::abs(map.origin_x_m) <= kMaxOriginM && std::abs(map.origin_y_m) <= kMaxOriginM &&
               std::isfinite(map.origin_yaw_rad))) {
    text << "map origin (" << map.origin_x_m << ", " << map.origin_y_m << ", " << map.origin_yaw_rad
         << ") is not finite within " << kMaxOriginM << " m";
  } else {
    return;
  }
  throw std::invalid_argument(text.str());
}

OccupancyMap resampleMap(const OccupancyMap& map, double resolution_m) {
  if (!(resolution_m >= kMinResolutionM && resolution_m <= kMaxResolutionM)) {
    std::ostringstream text;
    text << "resolution " << resolution_m << " m is not a finite number in [" << kMinResolutionM
         << ", " << kMaxResolutionM << "]";
    throw std::invalid_argument(text.str());
  }
  const double cells = std::round(map.width * map.resolution_m / resolution_m) *
                       std::round(map.height * map.resolution_m / resolution_m);
  if (!(cells <= double(kMaxMapCells))) {
    std::ostringstream text;
    text << "resolution " << resolution_m << " m would make " << cells
         << " cells of this map, more than the limit of " << kMaxMapCells;
    throw std::invalid_argument(text.str());
  }
  OccupancyMap out;
  out.resolution_m = resolution_m;
  out.origin_x_m = map.origin_x_m;
  out.origin_y_m = map.origin_y_m;
  out.origin_yaw_rad = map.origin_yaw_rad;
  const double ratio = map.resolution_m / resolution_m;
  out.width = static_cast<unsigned>(std::lround(map.width * ratio));
  out.height = static_cast<unsigned>(std::lround(map.height * ratio));
  out.data.resize(static_cast<std::size_t>(out.width) * out.height);
  for (unsigned y = 0; y < out.height; ++y) {
    const unsigned sy = std::min(map.height - 1, static_cast<unsigned>((y + 0.5) / ratio));
    for (unsigned x = 0; x < out.width; ++x) {
      const unsigned sx = std::min(map.width - 1, static_cast<unsigned>((x + 0.5) / ratio));
      out.data[y * out.width + x] = map.data[sy * map.width + sx];
    }
  }
  return out;
}

}  // namespace shoring_nav
