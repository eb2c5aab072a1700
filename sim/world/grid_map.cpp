#include "sim/world/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/fs.hpp"
#include "core/text.hpp"
#include "sim/world/yaml_reader.hpp"

namespace rlnav {

// A character for a message: itself when printable, else its byte value (a UTF-8 BOM, a tab).
static std::string printable(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return "'" + std::string(1, c) + "'";
  char b[16];
  std::snprintf(b, sizeof b, "byte 0x%02X", u);
  return b;
}

std::size_t GridMap::count(Cell kind) const {
  std::size_t n = 0;
  for (Cell c : cells) n += (c == kind);
  return n;
}

CellXY GridMap::cell_at(double wx, double wy) const {
  // Far outside any map (or not a number): a cell outside it, never an int overflow.
  auto index = [](double v) {
    const double f = std::floor(v);
    return f >= -1e9 && f <= 1e9 ? static_cast<int>(f) : -1000000000;
  };
  return {index((wx - origin_x) / resolution), index((wy - origin_y) / resolution)};
}

GridMap parse_ascii_map(const std::string& text, const std::string& source) {
  std::vector<std::pair<int, std::string>> rows;  // (line number, content)
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  int last_content = 0;
  std::vector<std::pair<int, std::string>> raw;
  while (std::getline(in, line)) {
    ++lineno;
    // A UTF-8 byte order mark (what some editors write first) is not part of the map.
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == ';') continue;
    raw.emplace_back(lineno, line);
    if (!line.empty()) last_content = static_cast<int>(raw.size());
  }
  raw.resize(static_cast<std::size_t>(last_content));  // trailing blank lines are not rows
  for (auto& r : raw) {
    if (r.second.empty()) throw InputError(source + ":" + std::to_string(r.first) + ": empty row inside the map");
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(source + ": map has no rows");
  // Sizes are checked before the grid is allocated.
  for (const auto& [ln, s] : rows)
    if (s.size() != rows[0].second.size())
      throw InputError(source + ":" + std::to_string(ln) + ": row has " + std::to_string(s.size()) +
                       " cells, expected " + std::to_string(rows[0].second.size()) + " (rows must have equal length)");
  const auto width = static_cast<long long>(rows[0].second.size()), height = static_cast<long long>(rows.size());
  if (width > kMaxMapSide || height > kMaxMapSide || width * height > kMaxMapCells)
    throw InputError(source + ": map of " + std::to_string(width) + " x " + std::to_string(height) + " cells exceeds the limit (" +
                     std::to_string(kMaxMapCells) + " cells, sides up to " + std::to_string(kMaxMapSide) + ")");
  GridMap m;
  m.source = source;
  m.width = static_cast<int>(width);
  m.height = static_cast<int>(height);
  m.cells.assign(static_cast<std::size_t>(m.width) * m.height, Cell::Free);
  for (int r = 0; r < m.height; ++r) {
    const auto& [ln, s] = rows[r];
    const int y = m.height - 1 - r;
    for (int x = 0; x < m.width; ++x) {
      Cell c = Cell::Free;
      switch (s[x]) {
        case '#': c = Cell::Occupied; break;
        case '.': break;
        case 'S':
          if (m.start) throw InputError(source + ":" + std::to_string(ln) + ": second start 'S'");
          m.start = CellXY{x, y};
          break;
        case 'G':
          if (m.goal) throw InputError(source + ":" + std::to_string(ln) + ": second goal 'G'");
          m.goal = CellXY{x, y};
          break;
        default:
          throw InputError(source + ":" + std::to_string(ln) + ": column " + std::to_string(x + 1) + ": unknown character " +
                           printable(s[x]) + " (expected # . S G)");
      }
      m.cells[static_cast<std::size_t>(y) * m.width + x] = c;
    }
  }
  return m;
}

std::string ascii_map(const GridMap& m) {
  std::string s;
  s.reserve(static_cast<std::size_t>((m.width + 1) * m.height));
  for (int y = m.height - 1; y >= 0; --y) {
    for (int x = 0; x < m.width; ++x) s += m.free(x, y) ? '.' : '#';
    s += '\n';
  }
  return s;
}

GridMap load_ascii_map(const std::string& file) { return parse_ascii_map(read_text_file(file), file); }

namespace {

// Reads the PGM header token by token, skipping '#' comments.
struct PgmReader {
  const std::string& d;
  const std::string& file;
  std::size_t pos = 0;
  long long token() {
    for (;;) {
      while (pos < d.size() && std::isspace(static_cast<unsigned char>(d[pos]))) ++pos;
      if (pos < d.size() && d[pos] == '#') {
        while (pos < d.size() && d[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    if (pos >= d.size()) throw InputError(file + ": bad PGM header: unexpected end of file");
    if (!std::isdigit(static_cast<unsigned char>(d[pos])))
      throw InputError(file + ": bad PGM header: expected a number at byte " + std::to_string(pos));
    long long v = 0;
    while (pos < d.size() && std::isdigit(static_cast<unsigned char>(d[pos]))) {
      v = v * 10 + (d[pos] - '0');
      if (v > 1000000000LL) throw InputError(file + ": bad PGM header: number too large");
      ++pos;
    }
    return v;
  }
};

}  // namespace

static GridMap read_pgm_map(const std::string& yaml_file, const std::string& ifile, double res,
                            const std::vector<double>& origin, bool negate, double occ, double fre);

GridMap load_ros_map(const std::string& yaml_file) {
  YamlReader y(load_yaml_file(yaml_file), yaml_file);
  const std::string image = y.get_string("image");
  const double res = y.get_double("resolution");
  const auto origin = y.get_doubles("origin", 3);
  const YAML::Node neg = y.raw("negate");
  bool negate;
  try {
    negate = neg.as<int>() != 0;
  } catch (const YAML::Exception&) {
    negate = YamlReader::as_bool(neg, y.where("negate"));
  }
  const double occ = y.get_double("occupied_thresh");
  const double fre = y.get_double("free_thresh");
  const std::string mode = y.get_string("mode", "trinary");
  y.finish();
  if (!(res >= kMinCellSize && res <= kMaxCellSize)) y.fail("resolution", "must be in [0.001, 1000] metres per pixel");
  if (occ < 0 || occ > 1) y.fail("occupied_thresh", "must be in [0, 1]");
  if (fre < 0 || fre > 1) y.fail("free_thresh", "must be in [0, 1]");
  if (fre > occ) y.fail("free_thresh", "must not exceed occupied_thresh");
  if (mode != "trinary") y.fail("mode", "only 'trinary' is supported, got '" + mode + "'");
  if (origin[2] != 0.0) y.fail("origin", "rotated maps (yaw != 0) are not supported");
  // Far origins are refused: 1e300 put the robot at x = 1e300, where no sensor or physics works.
  if (std::abs(origin[0]) > kMaxOriginM || std::abs(origin[1]) > kMaxOriginM)
    y.fail("origin", "must lie within " + std::to_string(static_cast<long long>(kMaxOriginM)) + " m of the map frame's 0, got [" + shortest_text(origin[0]) +
                         ", " + shortest_text(origin[1]) + "]");

  std::filesystem::path img = image;
  if (img.is_relative()) img = std::filesystem::path(yaml_file).parent_path() / img;
  const std::string ifile = img.string();
  // An image error names the chain: this YAML, then the image (whose path starts the message).
  try {
    return read_pgm_map(yaml_file, ifile, res, origin, negate, occ, fre);
  } catch (const InputError& e) {
    throw InputError(yaml_file + ": image " + e.what());
  }
}

static GridMap read_pgm_map(const std::string& yaml_file, const std::string& ifile, double res,
                            const std::vector<double>& origin, bool negate, double occ, double fre) {
  const std::string d = read_text_file(ifile);
  if (d.size() < 2 || d[0] != 'P' || (d[1] != '5' && d[1] != '2'))
    throw InputError(ifile + ": bad PGM header: expected magic P5 or P2");
  const bool binary = d[1] == '5';
  PgmReader r{d, ifile, 2};
  const long long w = r.token(), h = r.token(), maxval = r.token();
  if (w <= 0 || h <= 0) throw InputError(ifile + ": bad PGM header: non-positive size");
  if (maxval <= 0 || maxval > 65535) throw InputError(ifile + ": bad PGM header: maxval must be 1..65535");
  if (w > kMaxMapSide || h > kMaxMapSide || w * h > kMaxMapCells)
    throw InputError(ifile + ": image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels exceeds the limit (" +
                     std::to_string(kMaxMapCells) + " cells, sides up to " + std::to_string(kMaxMapSide) + ")");
  const std::size_t n = static_cast<std::size_t>(w * h);
  // The header's size is checked against the data before anything is allocated for it: a
  // pixel takes at least one byte (binary) or two characters (ASCII, with its separator).
  const std::size_t rest = d.size() - std::min(d.size(), r.pos + (binary ? 1 : 0));  // binary: one whitespace first
  if (binary ? n > rest : n > rest / 2 + 1)
    throw InputError(ifile + ": truncated pixel data: the header promises " + std::to_string(w) + " x " + std::to_string(h) +
                     " pixels, the file has " + std::to_string(rest) + " bytes after it");
  std::vector<int> px(n);
  if (binary) {
    if (r.pos >= d.size() || !std::isspace(static_cast<unsigned char>(d[r.pos])))
      throw InputError(ifile + ": bad PGM header: no whitespace before pixel data");
    ++r.pos;
    const std::size_t bpp = maxval > 255 ? 2 : 1;
    if (d.size() - r.pos < n * bpp)
      throw InputError(ifile + ": truncated pixel data: expected " + std::to_string(n * bpp) + " bytes, found " +
                       std::to_string(d.size() - r.pos));
    for (std::size_t i = 0; i < n; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(d.data() + r.pos + i * bpp);
      px[i] = bpp == 1 ? p[0] : (p[0] << 8 | p[1]);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      long long v;
      try {
        v = r.token();
      } catch (const InputError&) {
        throw InputError(ifile + ": truncated pixel data: expected " + std::to_string(n) + " values, found " +
                         std::to_string(i));
      }
      px[i] = static_cast<int>(v);
    }
  }
  GridMap m;
  m.source = yaml_file;
  m.width = static_cast<int>(w);
  m.height = static_cast<int>(h);
  m.resolution = res;
  m.origin_x = origin[0];
  m.origin_y = origin[1];
  m.cells.resize(n);
  for (int row = 0; row < m.height; ++row) {
    const int yy = m.height - 1 - row;  // image rows are top first
    for (int x = 0; x < m.width; ++x) {
      const int v = px[static_cast<std::size_t>(row) * m.width + x];
      if (v > maxval) throw InputError(ifile + ": pixel value " + std::to_string(v) + " exceeds maxval");
      const double mv = static_cast<double>(maxval);
      const double p = negate ? v / mv : (mv - v) / mv;
      Cell c = Cell::Unknown;
      if (p > occ) c = Cell::Occupied;
      else if (p < fre) c = Cell::Free;
      m.cells[static_cast<std::size_t>(yy) * m.width + x] = c;
    }
  }
  return m;
}

GridMap load_map(const std::string& file) {
  const std::string ext = std::filesystem::path(file).extension().string();
  if (ext == ".txt") return load_ascii_map(file);
  if (ext == ".yaml" || ext == ".yml") return load_ros_map(file);
  throw InputError(file + ": unknown map format '" + ext + "' (expected .txt ASCII or .yaml map_server)");
}

}  // namespace rlnav
