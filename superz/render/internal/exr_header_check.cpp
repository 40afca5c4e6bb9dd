#include "superz/render/internal/exr_header_check.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "superz/base/check.h"

namespace superz {
namespace {

constexpr std::uint32_t kMagic = 20000630;  // OpenEXR's, little endian on disk
constexpr std::uint32_t kLongNames = 0x400, kMultiPart = 0x1000;

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": OpenEXR header: " + what);
}

std::uint32_t Le32(const unsigned char* b) {
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
         std::uint32_t(b[3]) << 24;
}

// A NUL-terminated name of at most `limit` characters at the stream's position ("" at a
// header's end).
std::string ReadName(std::ifstream& in, const std::filesystem::path& path, std::size_t limit,
                     const char* what) {
  std::string name;
  for (int c; (c = in.get()) != 0;) {
    if (c == EOF) Fail(path, std::string("the file ends inside ") + what);
    if (name.size() == limit)
      Fail(path, std::string("found ") + what + " longer than " + std::to_string(limit) +
                     " characters, expected at most that");
    name += char(c);
  }
  return name;
}

}  // namespace

void CheckExrHeaders(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot be opened");
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  in.seekg(0);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), 8))
    Fail(path, "found " + std::to_string(size) + " bytes, expected at least 8");
  if (Le32(head) != kMagic) Fail(path, "found no OpenEXR magic number, expected an OpenEXR file");
  const std::uint32_t flags = Le32(head + 4);
  const std::size_t limit = (flags & kLongNames) ? 255 : 31;
  // One header, or with the multi-part flag a sequence ended by an empty one.
  for (int part = 0;; ++part) {
    int attributes = 0;
    for (;;) {
      const std::string name = ReadName(in, path, limit, "an attribute name");
      if (name.empty()) break;
      const std::string type = ReadName(in, path, limit, "an attribute type");
      unsigned char bytes[4];
      if (!in.read(reinterpret_cast<char*>(bytes), 4))
        Fail(path, "the file ends inside attribute '" + name + "'");
      const std::uint64_t value_size = Le32(bytes);
      const std::uint64_t left = size - std::uint64_t(in.tellg());
      if (value_size > left || value_size > 0x7fffffff)
        Fail(path, "found attribute '" + name + "' (" + type + ") of " +
                       std::to_string(value_size) + " bytes, expected at most the " +
                       std::to_string(left) + " bytes left in the file");
      in.seekg(std::streamoff(value_size), std::ios::cur);
      ++attributes;
    }
    if (!(flags & kMultiPart) || attributes == 0) return;
    if (part > 1000) Fail(path, "found more than 1000 parts, expected fewer");
  }
}

}  // namespace superz
