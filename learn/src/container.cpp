#include "container.h"

#include <array>
#include <cstring>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"

namespace pcl_gaml::learn::detail {

namespace {
constexpr char kMagic[8] = {'P', 'C', 'L', 'G', 'A', 'M', 'L', '\n'};

const char* kindName(FileKind k) {
  switch (k) {
    case FileKind::kModel: return "model";
    case FileKind::kCheckpoint: return "checkpoint";
    case FileKind::kEmbedding: return "object embedding";
  }
  return "unknown";
}

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

struct Reader {
  const std::string& bytes;
  const std::string& path;
  size_t pos = 0;
  template <typename T>
  T get(const char* field) {
    if (pos + sizeof(T) > bytes.size()) throw FormatError(path, field, "file is truncated");
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string take(uint64_t n, const char* field) {
    if (n > bytes.size() - pos) throw FormatError(path, field, "file is truncated");
    std::string s = bytes.substr(pos, n);
    pos += n;
    return s;
  }
};
}  // namespace

uint32_t crc32(const void* data, size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void writeContainer(const std::string& path, FileKind kind, const Container& c) {
  std::string out(kMagic, sizeof(kMagic));
  put(out, kFormatVersion);
  put(out, static_cast<uint32_t>(kind));
  put(out, static_cast<uint64_t>(c.json.size()));
  out += c.json;
  put(out, static_cast<uint64_t>(c.blob.size()));
  out += c.blob;
  put(out, crc32(out.data(), out.size()));
  io::writeFileAtomically(path, out);
}

Container readContainer(const std::string& path, FileKind kind) {
  const std::string bytes = io::readFile(path);
  Reader r{bytes, path};
  if (r.take(sizeof(kMagic), "magic") != std::string(kMagic, sizeof(kMagic)))
    throw FormatError(path, "magic", std::string("not a pcl_gaml ") + kindName(kind) + " file");
  const auto version = r.get<uint32_t>("version");
  if (version != kFormatVersion)
    throw FormatError(path, "version", "format version " + std::to_string(version) + ", this build reads " +
                                           std::to_string(kFormatVersion));
  const auto got = r.get<uint32_t>("kind");
  if (got != static_cast<uint32_t>(kind))
    throw FormatError(path, "kind", std::string("expected a ") + kindName(kind) + " file, got a " +
                                        kindName(static_cast<FileKind>(got)) + " file");
  Container c;
  c.json = r.take(r.get<uint64_t>("json size"), "json");
  c.blob = r.take(r.get<uint64_t>("blob size"), "blob");
  const size_t covered = r.pos;
  const auto stored = r.get<uint32_t>("crc32");
  if (stored != crc32(bytes.data(), covered)) throw FormatError(path, "crc32", "checksum mismatch: the file is corrupt");
  if (r.pos != bytes.size()) throw FormatError(path, "crc32", "trailing bytes after the checksum");
  return c;
}

}  // namespace pcl_gaml::learn::detail
