#include "pcl_gaml/io/ply.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/texture_colours.h"

namespace pcl_gaml::io {

namespace {

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };

bool parseType(const std::string& s, Type& t) {
  if (s == "char" || s == "int8")
    t = Type::I8;
  else if (s == "uchar" || s == "uint8")
    t = Type::U8;
  else if (s == "short" || s == "int16")
    t = Type::I16;
  else if (s == "ushort" || s == "uint16")
    t = Type::U16;
  else if (s == "int" || s == "int32")
    t = Type::I32;
  else if (s == "uint" || s == "uint32")
    t = Type::U32;
  else if (s == "float" || s == "float32")
    t = Type::F32;
  else if (s == "double" || s == "float64")
    t = Type::F64;
  else
    return false;
  return true;
}

size_t sizeOf(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    case Type::F64:
      return 8;
  }
  return 0;
}

bool isInteger(Type t) { return t != Type::F32 && t != Type::F64; }

/// What a colour channel of this type is scaled by to land in [0, 1].
float colorScale(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8:
      return 1.f / 255.f;
    case Type::I16:
    case Type::U16:
      return 1.f / 65535.f;
    default:
      return 1.f;
  }
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::U8;
  Type type = Type::F32;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> props;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

bool hostIsLittleEndian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Reads scalar values of the body, in ASCII or binary, and reports where it failed.
class BodyReader {
 public:
  enum class Status { Ok, End, Bad };

  BodyReader(const std::string& data, size_t begin, Format format)
      : p_(data.data() + begin),
        end_(data.data() + data.size()),
        format_(format),
        swap_(format != Format::Ascii && (format == Format::BinaryLE) != hostIsLittleEndian()) {}

  Status read(Type t, double& out) {
    return format_ == Format::Ascii ? readAscii(t, out) : readBinary(t, out);
  }
  /// The token that made the last read fail (ASCII only).
  const std::string& badToken() const { return bad_token_; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

 private:
  Status readAscii(Type t, double& out) {
    while (p_ < end_ && std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    if (p_ == end_) return Status::End;
    const char* start = p_;
    while (p_ < end_ && !std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    const std::string token(start, p_);
    char* stop = nullptr;
    out = std::strtod(token.c_str(), &stop);
    if (stop != token.c_str() + token.size() || (isInteger(t) && out != std::floor(out))) {
      bad_token_ = token;
      return Status::Bad;
    }
    return Status::Ok;
  }

  template <typename T>
  double take() {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, p_, sizeof(T));
    if (swap_) std::reverse(bytes, bytes + sizeof(T));
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    p_ += sizeof(T);
    return static_cast<double>(v);
  }

  Status readBinary(Type t, double& out) {
    if (remaining() < sizeOf(t)) return Status::End;
    switch (t) {
      case Type::I8:
        out = take<int8_t>();
        break;
      case Type::U8:
        out = take<uint8_t>();
        break;
      case Type::I16:
        out = take<int16_t>();
        break;
      case Type::U16:
        out = take<uint16_t>();
        break;
      case Type::I32:
        out = take<int32_t>();
        break;
      case Type::U32:
        out = take<uint32_t>();
        break;
      case Type::F32:
        out = take<float>();
        break;
      case Type::F64:
        out = take<double>();
        break;
    }
    return Status::Ok;
  }

  const char* p_;
  const char* end_;
  Format format_;
  bool swap_;
  std::string bad_token_;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  size_t body_begin = 0;
  std::string texture_file;  ///< "comment TextureFile NAME" (BOP's textured models, MeshLab)
};

Header parseHeader(const std::string& data, const std::string& path) {
  Header h;
  size_t pos = 0;
  int line_no = 0;
  bool have_format = false;
  auto fail = [&](const std::string& what) -> FormatError {
    return FormatError(path, "header", "line " + std::to_string(line_no) + ": " + what);
  };
  while (true) {
    if (pos >= data.size()) throw FormatError(path, "header", "no 'end_header' line (not a PLY file?)");
    size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) nl = data.size();
    std::string line = data.substr(pos, nl - pos);
    pos = std::min(nl + 1, data.size());  // a last line without '\n' leaves an empty body
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != "ply") throw FormatError(path, "header", "does not start with 'ply' (not a PLY file)");
      continue;
    }
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    if (word == "comment") {
      std::string key, name;
      ss >> key;
      std::getline(ss >> std::ws, name);
      if (key == "TextureFile" && !name.empty() && h.texture_file.empty()) h.texture_file = name;
      continue;
    }
    if (word.empty() || word == "obj_info") continue;
    if (word == "end_header") break;
    if (word == "format") {
      std::string fmt, version;
      ss >> fmt >> version;
      if (fmt == "ascii")
        h.format = Format::Ascii;
      else if (fmt == "binary_little_endian")
        h.format = Format::BinaryLE;
      else if (fmt == "binary_big_endian")
        h.format = Format::BinaryBE;
      else
        throw fail("unknown format '" + fmt + "'");
      have_format = true;
    } else if (word == "element") {
      Element e;
      std::string count;
      ss >> e.name >> count;
      char* stop = nullptr;
      const long long n = std::strtoll(count.c_str(), &stop, 10);
      if (e.name.empty() || count.empty() || stop != count.c_str() + count.size() || n < 0)
        throw fail("bad element line '" + line + "'");
      e.count = n;
      h.elements.push_back(std::move(e));
    } else if (word == "property") {
      if (h.elements.empty()) throw fail("property before any element");
      Property p;
      std::string type;
      ss >> type;
      if (type == "list") {
        std::string count_type, item_type;
        ss >> count_type >> item_type >> p.name;
        p.is_list = true;
        if (!parseType(count_type, p.count_type) || !isInteger(p.count_type) ||
            !parseType(item_type, p.type) || p.name.empty())
          throw FormatError(path, h.elements.back().name + "." + (p.name.empty() ? "?" : p.name),
                            "bad list property line '" + line + "'");
      } else {
        ss >> p.name;
        if (!parseType(type, p.type) || p.name.empty())
          throw FormatError(path, h.elements.back().name + "." + (p.name.empty() ? "?" : p.name),
                            "unknown property type '" + type + "'");
      }
      h.elements.back().props.push_back(std::move(p));
    } else {
      throw fail("unknown keyword '" + word + "'");
    }
  }
  if (!have_format) throw FormatError(path, "header", "no 'format' line");
  h.body_begin = pos;
  return h;
}

/// Where each vertex property goes: 0-2 position, 3-5 normal, 6-8 colour, 9-10 texture
/// coordinates, -1 skipped.
constexpr int kVertexSlots = 11;
int vertexSlot(const std::string& name) {
  static const char* names[] = {"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "texture_u", "texture_v"};
  for (int i = 0; i < kVertexSlots; ++i)
    if (name == names[i]) return i;
  if (name == "s") return 9;
  if (name == "t") return 10;
  if (name == "r") return 6;
  if (name == "g") return 7;
  if (name == "b") return 8;
  if (name == "diffuse_red") return 6;
  if (name == "diffuse_green") return 7;
  if (name == "diffuse_blue") return 8;
  return -1;
}

}  // namespace

TriangleMesh readPly(const std::string& path, bool texture_colours) {
  const std::string data = readFile(path);
  const Header header = parseHeader(data, path);
  BodyReader body(data, header.body_begin, header.format);
  TriangleMesh mesh;
  bool have_vertices = false;
  std::vector<Eigen::Vector2f> uvs;

  for (const Element& e : header.elements) {
    if (e.props.empty()) continue;
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    std::vector<int> slot(e.props.size(), -1);
    std::vector<float> scale(e.props.size(), 1.f);
    bool has[kVertexSlots] = {false};
    int face_prop = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      if (is_vertex && !p.is_list) {
        slot[k] = vertexSlot(p.name);
        if (slot[k] >= 0) {
          if (has[slot[k]]) throw FormatError(path, e.name + "." + p.name, "property given twice");
          has[slot[k]] = true;
          if (slot[k] >= 6 && slot[k] <= 8) scale[k] = colorScale(p.type);
        }
      }
      if (is_face && p.is_list && face_prop < 0 && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (!isInteger(p.type))
          throw FormatError(path, e.name + "." + p.name, "face indices must have an integer type");
        face_prop = static_cast<int>(k);
      }
    }
    if (is_vertex) {
      if (have_vertices) throw FormatError(path, "vertex", "more than one vertex element");
      have_vertices = true;
      for (const char* axis : {"x", "y", "z"})
        if (!has[vertexSlot(axis)])
          throw FormatError(path, std::string("vertex.") + axis, "missing vertex property");
    }
    const bool with_normals = is_vertex && has[3] && has[4] && has[5];
    const bool with_colors = is_vertex && has[6] && has[7] && has[8];
    const bool with_uvs = is_vertex && has[9] && has[10];
    // Never trust the header's count for an allocation: a corrupt one could ask for terabytes.
    const size_t reserve = static_cast<size_t>(std::min<int64_t>(e.count, body.remaining() + 1));
    if (is_vertex) {
      mesh.vertices.reserve(reserve);
      if (with_normals) mesh.normals.reserve(reserve);
      if (with_colors) mesh.colors.reserve(reserve);
      if (with_uvs) uvs.reserve(reserve);
    } else if (is_face && face_prop >= 0) {
      mesh.faces.reserve(reserve);
    }

    std::vector<int> polygon;
    for (int64_t i = 0; i < e.count; ++i) {
      float v[kVertexSlots] = {0.f};
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        auto fail = [&](BodyReader::Status st, const char* what) -> FormatError {
          std::string msg = st == BodyReader::Status::End
                                ? std::string("file ends inside ") + e.name + " " + std::to_string(i) +
                                      " of " + std::to_string(e.count) + " (truncated?)"
                                : "'" + body.badToken() + "' is not a valid " + what + " in " + e.name + " " +
                                      std::to_string(i);
          return FormatError(path, e.name + "." + p.name, msg);
        };
        double value = 0.0;
        if (!p.is_list) {
          const auto st = body.read(p.type, value);
          if (st != BodyReader::Status::Ok) throw fail(st, "value");
          if (slot[k] >= 0) v[slot[k]] = static_cast<float>(value * scale[k]);
          continue;
        }
        auto st = body.read(p.count_type, value);
        if (st != BodyReader::Status::Ok) throw fail(st, "list length");
        if (value < 0)
          throw FormatError(path, e.name + "." + p.name,
                            "negative list length in " + e.name + " " + std::to_string(i));
        // Every item takes at least one byte, so a longer list cannot fit in what is left.
        if (value > static_cast<double>(body.remaining())) throw fail(BodyReader::Status::End, "");
        const int64_t n = static_cast<int64_t>(value);
        const bool keep = static_cast<int>(k) == face_prop;
        if (keep) polygon.clear();
        for (int64_t j = 0; j < n; ++j) {
          st = body.read(p.type, value);
          if (st != BodyReader::Status::Ok) throw fail(st, "list item");
          if (keep) {
            if (value < 0 || value > INT32_MAX) {
              std::ostringstream shown;  // not a cast to an integer: 1e116 does not fit one
              shown << value;
              throw FormatError(path, e.name + "." + p.name,
                                "index " + shown.str() + " in " + e.name + " " + std::to_string(i) + " is out of range");
            }
            polygon.push_back(static_cast<int>(value));
          }
        }
        // Fan triangulation; polygons with fewer than 3 corners carry no area and are dropped.
        if (keep)
          for (size_t c = 2; c < polygon.size(); ++c)
            mesh.faces.emplace_back(polygon[0], polygon[c - 1], polygon[c]);
      }
      if (is_vertex) {
        mesh.vertices.emplace_back(v[0], v[1], v[2]);
        if (with_normals) mesh.normals.emplace_back(v[3], v[4], v[5]);
        if (with_colors) mesh.colors.emplace_back(v[6], v[7], v[8]);
        if (with_uvs) uvs.emplace_back(v[9], v[10]);
      }
    }
  }

  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[i][k] >= n)
        throw FormatError(path, "face.vertex_indices",
                          "triangle " + std::to_string(i) + " indexes vertex " +
                              std::to_string(mesh.faces[i][k]) + " but there are " + std::to_string(n) +
                              " vertices");
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw FormatError(path, "vertex.x", "vertex " + std::to_string(i) + " is not finite");
  // A texture named by the header and mapped by the vertices' texture coordinates colours a
  // mesh without vertex colours (when OpenCV reads it; else it stays without colours).
  if (texture_colours && mesh.colors.empty() && !uvs.empty() && !header.texture_file.empty()) {
    const std::string file = fileBesideMesh(path, header.texture_file);
    if (!file.empty()) {
      const cv::Mat texture = cv::imread(file, cv::IMREAD_COLOR);
      if (!texture.empty())
        mesh.colors = textureVertexColours(mesh.vertices, mesh.faces, uvs, texture, Eigen::Vector3f::Constant(0.6f));
    }
  }
  return mesh;
}

namespace {

template <typename T>
void putLE(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!hostIsLittleEndian()) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

void writePly(const std::string& path, const TriangleMesh& mesh) {
  mesh.validate("writePly " + path);
  const bool normals = !mesh.normals.empty();
  const bool colors = !mesh.colors.empty();
  std::string out;
  out += "ply\nformat binary_little_endian 1.0\ncomment written by pcl_gaml\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(mesh.faces.size()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.vertices.size() * (12 + (normals ? 12 : 0) + (colors ? 3 : 0)) +
              mesh.faces.size() * 13);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) putLE<float>(out, mesh.vertices[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) putLE<float>(out, mesh.normals[i][k]);
    if (colors)
      for (int k = 0; k < 3; ++k) {
        const float c = std::isfinite(mesh.colors[i][k]) ? std::clamp(mesh.colors[i][k], 0.f, 1.f) : 0.f;
        putLE<uint8_t>(out, static_cast<uint8_t>(std::lround(c * 255.f)));
      }
  }
  for (const auto& f : mesh.faces) {
    putLE<uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) putLE<int32_t>(out, f[k]);
  }
  writeFileAtomically(path, out);
}

}  // namespace pcl_gaml::io
