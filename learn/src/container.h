#pragma once
// The one binary container behind model, checkpoint and embedding files:
//   "PCLGAML\n" | u32 version | u32 kind | u64 json size | json | u64 blob size | blob | u32 crc32
// Little-endian. The CRC covers every byte before it, so truncation and bit rot are caught.
#include <cstdint>
#include <string>

namespace pcl_gaml::learn::detail {

enum class FileKind : uint32_t { kModel = 1, kCheckpoint = 2, kEmbedding = 3 };
constexpr uint32_t kFormatVersion = 1;

struct Container {
  std::string json;
  std::string blob;
};

/// Atomic write (temp file + rename).
void writeContainer(const std::string& path, FileKind kind, const Container& content);
/// Throws IoError when missing, FormatError naming the field when the magic, version, kind,
/// sizes or checksum are wrong.
Container readContainer(const std::string& path, FileKind kind);

uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

}  // namespace pcl_gaml::learn::detail
