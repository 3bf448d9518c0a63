#include "agdds/splat/ply_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace agdds::splat {
namespace {

const char* const kStandardProperties[] = {"x",       "y",       "z",       "nx",      "ny",      "nz",
                                           "f_dc_0",  "f_dc_1",  "f_dc_2",  "opacity", "scale_0", "scale_1",
                                           "scale_2", "rot_0",   "rot_1",   "rot_2",   "rot_3"};

void put_f32(std::vector<char>& out, float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, 4);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(bits >> (8 * i)));  // little endian on any host
}

// Byte size of a PLY scalar type name (both the classic and the sized spellings), 0 if unknown.
int type_size(const std::string& t) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},   {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},  {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

double decode(const std::string& type, const unsigned char* p) {
  uint64_t bits = 0;
  const int n = type_size(type);
  for (int i = 0; i < n; ++i) bits |= uint64_t(p[i]) << (8 * i);
  if (type == "float" || type == "float32") {
    const uint32_t b32 = static_cast<uint32_t>(bits);
    float f;
    std::memcpy(&f, &b32, 4);
    return f;
  }
  if (type == "double" || type == "float64") {
    double d;
    std::memcpy(&d, &bits, 8);
    return d;
  }
  const bool is_signed = type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" ||
                         type == "int32";
  if (is_signed && n < 8 && (bits >> (8 * n - 1)) & 1u) return static_cast<double>(static_cast<int64_t>(bits | (~uint64_t(0) << (8 * n))));
  return static_cast<double>(bits);
}

}  // namespace

void write_3dgs_ply(const std::string& path, const GaussianMap& map, const PlyWriteOptions& options) {
  if (const std::string why = map.validate(); !why.empty())
    throw std::invalid_argument("write_3dgs_ply: invalid map: " + why);
  const int n = map.size();
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment agdds 3DGS map: isotropic Gaussians, SH degree 0\n"
         << "element vertex " << n << "\n";
  for (const char* p : kStandardProperties) header << "property float " << p << "\n";
  if (options.target_logit) header << "property float target_logit\n";
  header << "end_header\n";
  const int props = 17 + (options.target_logit ? 1 : 0);
  std::vector<char> body;
  body.reserve(static_cast<size_t>(n) * props * 4);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) put_f32(body, map.means(i, k));
    for (int k = 0; k < 3; ++k) put_f32(body, 0.f);  // normals: unused by 3DGS
    for (int k = 0; k < 3; ++k) put_f32(body, map.colors(i, k));
    put_f32(body, map.opacity_logits(i));
    for (int k = 0; k < 3; ++k) put_f32(body, map.log_scales(i));
    put_f32(body, 1.f);  // identity rotation, w first
    for (int k = 0; k < 3; ++k) put_f32(body, 0.f);
    if (options.target_logit) put_f32(body, map.target_logits(i));
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("write_3dgs_ply: cannot create " + path + ": " + std::strerror(errno));
  const std::string h = header.str();
  f.write(h.data(), static_cast<std::streamsize>(h.size()));
  f.write(body.data(), static_cast<std::streamsize>(body.size()));
  f.close();
  if (!f) throw std::runtime_error("write_3dgs_ply: write to " + path + " failed: " + std::strerror(errno));
}

GaussianMap read_3dgs_ply(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("read_3dgs_ply: cannot open " + path + ": " + std::strerror(errno));
  auto fail = [&](const std::string& why) -> std::runtime_error { return std::runtime_error("read_3dgs_ply: " + path + ": " + why); };
  std::string line;
  if (!std::getline(f, line) || line != "ply") throw fail("not a PLY file (first line is not 'ply')");
  struct Property {
    std::string name, type;
    size_t offset;
  };
  std::vector<Property> props;
  size_t stride = 0;
  long long count = -1;
  bool in_vertex = false, format_ok = false;
  for (;;) {
    if (!std::getline(f, line)) throw fail("header ends before end_header");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") break;
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      std::string fmt;
      ls >> fmt;
      if (fmt != "binary_little_endian") throw fail("format '" + fmt + "' is not supported (binary_little_endian only)");
      format_ok = true;
    } else if (word == "element") {
      std::string name;
      long long n = -1;
      ls >> name >> n;
      if (in_vertex || count >= 0) throw fail("only a single 'vertex' element is supported, found '" + name + "' too");
      if (name != "vertex") throw fail("first element is '" + name + "', expected 'vertex'");
      if (n < 0 || n > (1ll << 31) - 1) throw fail("bad vertex count in '" + line + "'");
      count = n;
      in_vertex = true;
    } else if (word == "property") {
      if (!in_vertex) throw fail("property outside the vertex element");
      std::string type, name;
      ls >> type >> name;
      if (type == "list") throw fail("list property '" + line + "' is not supported");
      const int size = type_size(type);
      if (size == 0) throw fail("unknown property type '" + type + "'");
      props.push_back({name, type, stride});
      stride += static_cast<size_t>(size);
    } else {
      throw fail("unexpected header line '" + line + "'");
    }
  }
  if (!format_ok) throw fail("no format line");
  if (count < 0) throw fail("no vertex element");
  auto find = [&](const std::string& name, bool required) -> const Property* {
    for (const Property& p : props)
      if (p.name == name) return &p;
    if (required) throw fail("missing vertex property '" + name + "'");
    return nullptr;
  };
  const Property* xyz[3] = {find("x", true), find("y", true), find("z", true)};
  const Property* dc[3] = {find("f_dc_0", true), find("f_dc_1", true), find("f_dc_2", true)};
  const Property* opacity = find("opacity", true);
  const Property* scale[3] = {find("scale_0", true), find("scale_1", true), find("scale_2", true)};
  const Property* target = find("target_logit", false);

  std::vector<unsigned char> body(static_cast<size_t>(count) * stride);
  f.read(reinterpret_cast<char*>(body.data()), static_cast<std::streamsize>(body.size()));
  if (static_cast<size_t>(f.gcount()) != body.size())
    throw fail("body holds " + std::to_string(f.gcount()) + " bytes, expected " + std::to_string(body.size()) + " (" +
               std::to_string(count) + " vertices of " + std::to_string(stride) + " bytes)");
  GaussianMap map;
  map.resize(static_cast<int>(count));
  for (int i = 0; i < static_cast<int>(count); ++i) {
    const unsigned char* v = body.data() + static_cast<size_t>(i) * stride;
    auto get = [&](const Property* p) { return static_cast<float>(decode(p->type, v + p->offset)); };
    for (int k = 0; k < 3; ++k) {
      map.means(i, k) = get(xyz[k]);
      map.colors(i, k) = get(dc[k]);
    }
    map.opacity_logits(i) = get(opacity);
    const float s0 = get(scale[0]), s1 = get(scale[1]), s2 = get(scale[2]);
    map.log_scales(i) = s0 == s1 && s1 == s2 ? s0 : (s0 + s1 + s2) / 3.f;  // exact for our isotropic files
    map.target_logits(i) = target ? get(target) : 0.f;
  }
  if (const std::string why = map.validate(); !why.empty()) throw fail(why);
  return map;
}

}  // namespace agdds::splat
