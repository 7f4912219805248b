#include "pcl_gaml/io/off.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>
#include <vector>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"

namespace pcl_gaml::io {

namespace {

/// The file's text as lines without comments, blank lines skipped; each with its line number.
class LineReader {
 public:
  explicit LineReader(const std::string& text) : text_(text) {}

  /// The next non-blank line (comment stripped), false at the end of the file.
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      const size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view l(text_.data() + pos_, end - pos_);
      pos_ = end + 1;
      ++number_;
      if (const size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
      size_t b = 0;
      while (b < l.size() && isSpace(l[b])) ++b;
      l = l.substr(b);
      while (!l.empty() && isSpace(l.back())) l.remove_suffix(1);
      if (l.empty()) continue;
      line = l;
      return true;
    }
    return false;
  }
  int lineNumber() const { return number_; }
  /// Bytes not read yet: a bound on how many more lines the file can hold.
  size_t remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

 private:
  const std::string& text_;
  size_t pos_ = 0;
  int number_ = 0;
};

/// Splits a line at white space.
std::vector<std::string> tokens(std::string_view line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && LineReader::isSpace(line[i])) ++i;
    const size_t b = i;
    while (i < line.size() && !LineReader::isSpace(line[i])) ++i;
    if (i > b) out.emplace_back(line.substr(b, i - b));
  }
  return out;
}

bool parseNumber(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

bool parseIndex(const std::string& s, long long& out) {
  if (s.empty() || s.size() > 18) return false;
  char* end = nullptr;
  out = std::strtoll(s.c_str(), &end, 10);
  return end == s.c_str() + s.size();
}

struct Keyword {
  bool texture = false, colors = false, normals = false;
};

/// Parses "[ST][C][N][4][n]OFF"; false when `word` is not such a keyword.
bool parseKeyword(const std::string& word, Keyword& k, bool& four_d, bool& n_d) {
  if (word.size() < 3 || word.compare(word.size() - 3, 3, "OFF") != 0) return false;
  std::string_view p(word.data(), word.size() - 3);
  auto take = [&p](std::string_view prefix) {
    if (p.substr(0, prefix.size()) != prefix) return false;
    p.remove_prefix(prefix.size());
    return true;
  };
  k.texture = take("ST");
  k.colors = take("C");
  k.normals = take("N");
  four_d = take("4");
  n_d = take("n");
  return p.empty();
}

std::string lineField(const char* field, int line) { return std::string(field) + " (line " + std::to_string(line) + ")"; }

}  // namespace

TriangleMesh readOff(const std::string& path) {
  const std::string text = readFile(path);
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line)) throw FormatError(path, "header", "the file is empty");

  // The keyword, optional; "OFF" and the counts may share a line ("OFF 8 6 0", "OFF8 6 0").
  Keyword kw;
  std::vector<std::string> t = tokens(line);
  {
    std::string first = t[0];
    size_t glued = 0;  // "OFF490 518 0": the keyword followed by digits
    if (const size_t off = first.find("OFF"); off != std::string::npos && off + 3 < first.size() &&
                                               std::isdigit(static_cast<unsigned char>(first[off + 3])))
      glued = off + 3;
    const std::string word = glued ? first.substr(0, glued) : first;
    bool four_d = false, n_d = false;
    if (parseKeyword(word, kw, four_d, n_d)) {
      if (four_d || n_d)
        throw FormatError(path, "header", "'" + word + "': 4-D and n-D vertices are not supported, only 3-D");
      if (t.size() > 1 && t[1] == "BINARY")
        throw FormatError(path, "header", "binary OFF is not supported; convert it to ASCII OFF or PLY");
      if (glued) t[0] = first.substr(glued);
      else t.erase(t.begin());
      if (t.empty() && !lines.next(line)) throw FormatError(path, "counts", "the file ends after the header keyword");
      if (t.empty()) t = tokens(line);
    } else if (word.find("OFF") != std::string::npos || !std::isdigit(static_cast<unsigned char>(word[0]))) {
      throw FormatError(path, "header", "'" + word.substr(0, 40) + "' is not an OFF keyword ([ST][C][N]OFF)");
    }
  }
  const int counts_line = lines.lineNumber();
  long long nv = 0, nf = 0, ne = 0;
  if (t.size() < 2 || t.size() > 3 || !parseIndex(t[0], nv) || !parseIndex(t[1], nf) ||
      (t.size() == 3 && !parseIndex(t[2], ne)))
    throw FormatError(path, lineField("counts", counts_line), "expected 'vertices faces edges' as integers");
  if (nv < 0 || nf < 0 || ne < 0) throw FormatError(path, lineField("counts", counts_line), "a count is negative");
  // Each vertex and face takes a line of at least 2 bytes: a count beyond that is a lie,
  // refused before anything is allocated for it.
  const long long most = static_cast<long long>(lines.remaining() / 2 + 1);
  if (nv > most || nf > most || nv > std::numeric_limits<int>::max())
    throw FormatError(path, lineField("counts", counts_line),
                      std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces cannot fit in the " +
                          std::to_string(lines.remaining()) + " bytes that follow");

  TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<size_t>(nv));
  const size_t n_pos = 3, n_normal = kw.normals ? 3 : 0, needed = n_pos + n_normal + (kw.colors ? 3 : 0);
  bool colors_255 = false;
  std::vector<Eigen::Vector3f> colors;
  for (long long v = 0; v < nv; ++v) {
    // The element's name for a message, made only when one is thrown (not per vertex).
    const auto what = [&] { return "vertex " + std::to_string(v) + " of " + std::to_string(nv); };
    if (!lines.next(line)) throw FormatError(path, "vertices", "the file ends before " + what());
    t = tokens(line);
    const int ln = lines.lineNumber();
    if (t.size() < needed)
      throw FormatError(path, lineField("vertices", ln),
                        what() + " has " + std::to_string(t.size()) + " values, expected " + std::to_string(needed));
    double x[9];
    for (size_t k = 0; k < needed; ++k)
      if (!parseNumber(t[k], x[k]) || !std::isfinite(x[k]))
        throw FormatError(path, lineField("vertices", ln), what() + ": '" + t[k].substr(0, 40) + "' is not a finite number");
    mesh.vertices.emplace_back(float(x[0]), float(x[1]), float(x[2]));
    if (!mesh.vertices.back().allFinite())
      throw FormatError(path, lineField("vertices", ln), what() + " is beyond float range");
    if (kw.colors) {
      const size_t at = n_pos + n_normal;
      const Eigen::Vector3f c(static_cast<float>(x[at]), static_cast<float>(x[at + 1]), static_cast<float>(x[at + 2]));
      if ((c.array() < 0.f).any() || (c.array() > 255.f).any())
        throw FormatError(path, lineField("vertices", ln), what() + ": a colour value outside 0..255");
      colors_255 = colors_255 || (c.array() > 1.f).any();
      colors.push_back(c);
    }
  }
  if (kw.colors) {
    for (auto& c : colors) c /= colors_255 ? 255.f : 1.f;
    mesh.colors = std::move(colors);
  }

  // Faces; a face colour (3 or 4 values after the indices) is kept by giving the face its own
  // vertices, done once all faces are read and only when one has a colour.
  std::vector<Eigen::Vector3i> tris;
  std::vector<int> tri_face;  // face of each triangle
  std::vector<Eigen::Vector3f> face_colors;  // per face, NaN when none
  bool any_face_color = false, face_colors_255 = false;
  std::vector<int> poly;
  for (long long f = 0; f < nf; ++f) {
    const auto what = [&] { return "face " + std::to_string(f) + " of " + std::to_string(nf); };
    if (!lines.next(line)) throw FormatError(path, "faces", "the file ends before " + what());
    t = tokens(line);
    const int ln = lines.lineNumber();
    long long n = 0;
    if (!parseIndex(t[0], n) || n < 0)
      throw FormatError(path, lineField("faces", ln), what() + ": '" + t[0].substr(0, 40) + "' is not a vertex count");
    if (static_cast<long long>(t.size()) < n + 1)
      throw FormatError(path, lineField("faces", ln),
                        what() + " claims " + std::to_string(n) + " vertices and gives " + std::to_string(t.size() - 1));
    poly.clear();
    for (long long k = 0; k < n; ++k) {
      long long idx = 0;
      if (!parseIndex(t[k + 1], idx) || idx < 0 || idx >= nv)
        throw FormatError(path, lineField("faces", ln),
                          what() + ": '" + t[k + 1].substr(0, 40) + "' is not a vertex index below " + std::to_string(nv));
      poly.push_back(static_cast<int>(idx));
    }
    Eigen::Vector3f fc = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    const size_t extra = t.size() - static_cast<size_t>(n) - 1;
    if (extra == 3 || extra == 4) {
      double c[3];
      bool ok = true;
      for (int k = 0; k < 3; ++k) ok = ok && parseNumber(t[n + 1 + k], c[k]) && c[k] >= 0.0 && c[k] <= 255.0;
      if (!ok) throw FormatError(path, lineField("faces", ln), what() + ": its colour is not 3 values in 0..255");
      fc = Eigen::Vector3f(float(c[0]), float(c[1]), float(c[2]));
      any_face_color = true;
      face_colors_255 = face_colors_255 || (fc.array() > 1.f).any();
    }
    face_colors.push_back(fc);
    for (size_t k = 2; k < poly.size(); ++k) {  // a fan; faces of 1 or 2 vertices give none
      tris.emplace_back(poly[0], poly[k - 1], poly[k]);
      tri_face.push_back(static_cast<int>(f));
    }
  }

  if (!any_face_color) {
    mesh.faces = std::move(tris);
    return mesh;
  }
  // Face colours: every triangle gets its own three vertices coloured by its face (vertex
  // colours where a face has none, else grey).
  TriangleMesh split;
  split.vertices.reserve(tris.size() * 3);
  split.colors.reserve(tris.size() * 3);
  split.faces.reserve(tris.size());
  const Eigen::Vector3f grey(0.6f, 0.6f, 0.6f);
  for (size_t i = 0; i < tris.size(); ++i) {
    Eigen::Vector3f fc = face_colors[tri_face[i]];
    if (fc.allFinite() && face_colors_255) fc /= 255.f;
    const int base = static_cast<int>(split.vertices.size());
    for (int k = 0; k < 3; ++k) {
      split.vertices.push_back(mesh.vertices[tris[i][k]]);
      split.colors.push_back(fc.allFinite() ? fc : mesh.colors.empty() ? grey : mesh.colors[tris[i][k]]);
    }
    split.faces.emplace_back(base, base + 1, base + 2);
  }
  return split;
}

}  // namespace pcl_gaml::io
