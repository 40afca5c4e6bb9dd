#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "superz/base/check.h"
#include "superz/geometry/volume_io.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::TempDir;
using superz::testing::WriteBytes;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

void WriteRaw(const TempDir& dir, const std::string& name, const std::string& json,
              const std::string& data) {
  WriteBytes(dir / name, data);
  WriteBytes(dir / (name + ".json"), json);
}

TEST(RawReader, SidecarDirectionTurnsTheGrid) {
  TempDir dir;
  // i along world +y, j along world −x, k along +z: voxel (1, 2, 0) at (1 − 2·0.5, 2 + 1·0.25, 3).
  WriteRaw(dir, "turned.raw",
           R"({"dims":[2,3,1],"spacing":[0.25,0.5,1],"origin":[1,2,3],"type":"uint8",)"
           R"("direction":[[0,1,0],[-1,0,0],[0,0,1]]})",
           std::string(6, '\0'));
  const GridGeometry g = ReadVolumeInfo(dir / "turned.raw").geometry;
  EXPECT_TRUE(g.VoxelCentre(1, 2, 0).isApprox(Eigen::Vector3d(0.0, 2.25, 3.0)))
      << g.VoxelCentre(1, 2, 0);
  WriteRaw(dir, "bad.raw", R"({"dims":[1,1,1],"type":"uint8","direction":[[1,0,0],[0,1,0]]})",
           std::string(1, '\0'));
  EXPECT_THAT(
      [&] { ReadVolumeInfo(dir / "bad.raw"); },
      ThrowsMessage<InputError>(HasSubstr("bad.raw.json: direction: found [[1,0,0],[0,1,0]], "
                                          "expected 3 arrays of 3 numbers")));
  WriteRaw(dir, "flat.raw",
           R"({"dims":[1,1,1],"type":"uint8","direction":[[1,0,0],[1,0,0],[0,0,1]]})",
           std::string(1, '\0'));
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "flat.raw"); },
              ThrowsMessage<InputError>(HasSubstr("flat.raw.json: direction: found the direction "
                                                  "[[1, 1, 0], [0, 0, 0], [0, 0, 1]]")));
}

TEST(RawReader, ReadsEachTypeAndEndianness) {
  TempDir dir;
  WriteRaw(dir, "u8.raw",
           R"({"dims":[3,2,1],"spacing":[0.5,0.5,1.5],"origin":[1,2,3],"type":"uint8"})",
           std::string("\x00\x01\x02\x03\x04\x05", 6));
  const VolumeFileInfo info = ReadVolumeInfo(dir / "u8.raw");
  EXPECT_EQ(info.format, "raw");
  EXPECT_EQ(info.data_type, "uint8");
  const LabelVolume l8 = LoadLabelVolume(dir / "u8.raw");
  EXPECT_EQ(l8.geometry().dims, Eigen::Vector3i(3, 2, 1));
  EXPECT_TRUE(l8.geometry().spacing.isApprox(Eigen::Vector3d(0.5, 0.5, 1.5)));
  EXPECT_TRUE(l8.geometry().origin.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(l8.at(2, 1, 0), 5);
  EXPECT_EQ(l8.bits_per_label(), 8);

  WriteRaw(dir, "u16.raw", R"({"dims":[2,1,1],"type":"uint16","endian":"big"})",
           std::string("\x01\x02\x00\x09", 4));
  const LabelVolume l16 = LoadLabelVolume(dir / "u16.raw");
  EXPECT_EQ(l16.labels(), (std::vector<std::uint16_t>{0x0102, 9}));
  EXPECT_EQ(l16.bits_per_label(), 16);
  EXPECT_TRUE(l16.geometry().spacing.isApprox(Eigen::Vector3d::Ones()));

  WriteRaw(dir, "i16.raw", R"({"dims":[1,1,2],"type":"int16","endian":"little"})",
           std::string("\xfe\xff\x10\x00", 4));
  EXPECT_EQ(LoadScalarVolume(dir / "i16.raw").values(), (std::vector<float>{-2.0f, 16.0f}));

  const float f[2] = {0.25f, -8.5f};
  WriteRaw(dir, "f.raw", R"({"dims":[1,2,1],"type":"float32"})",
           std::string(reinterpret_cast<const char*>(f), 8));
  EXPECT_EQ(LoadScalarVolume(dir / "f.raw").values(), (std::vector<float>{0.25f, -8.5f}));
  // Big-endian float: bytes of 0.25f (0x3e800000) reversed from little-endian.
  WriteRaw(dir, "fb.raw", R"({"dims":[1,1,1],"type":"float32","endian":"big"})",
           std::string("\x3e\x80\x00\x00", 4));
  EXPECT_EQ(LoadScalarVolume(dir / "fb.raw").values(), (std::vector<float>{0.25f}));
}

TEST(RawReader, RejectsMissingFiles) {
  TempDir dir;
  EXPECT_THAT([&] { LoadLabelVolume(dir / "no.raw"); },
              ThrowsMessage<InputError>(HasSubstr("no.raw: file: found no such file")));
  WriteBytes(dir / "lonely.raw", "abc");
  EXPECT_THAT([&] { LoadLabelVolume(dir / "lonely.raw"); },
              ThrowsMessage<InputError>(
                  HasSubstr("lonely.raw.json: file: found no such file, expected a JSON sidecar")));
}

TEST(RawReader, RejectsBadSidecars) {
  TempDir dir;
  struct Case {
    std::string json, message;
  };
  const std::vector<Case> cases = {
      {R"({"dims":[2,2],"type":"uint8"})", "dims: found [2,2], expected an array of 3 positive"},
      {R"({"type":"uint8"})", "dims: found no such key"},
      {R"({"dims":[2,2,1.5],"type":"uint8"})", "dims: found [2,2,1.5]"},
      {R"({"dims":[2,2,1],"type":"int64"})",
       "type: found 'int64', expected one of uint8, uint16, int16, float32"},
      {R"({"dims":[2,2,1]})", "type: found no such key"},
      {R"({"dims":[2,2,1],"type":"uint8","endian":"middle"})",
       "endian: found \"middle\", expected \"little\" or \"big\""},
      {R"({"dims":[2,2,1],"type":"uint8","spacing":[1,0,1]})",
       "spacing: found 1 0 1, expected three finite spacings > 0"},
      {R"({"dims":[2,2,1],"type":"uint8","spacing":[1,-1,1]})", "spacing: found 1 -1 1"},
      {R"({"dims":[2,2,1],"type":"uint8","spacing":[1,1e999,1]})", "json: found a syntax error"},
      {R"({"dims":[2,2,1],"type":"uint8","spacing":"big"})",
       "spacing: found \"big\", expected an array of 3 numbers"},
      {R"({"dims":[0,2,1],"type":"uint8"})", "dims: found 0 x 2 x 1"},
      {R"({"dims":[3000000000,3000000000,3000000],"type":"uint8"})", "dims: found 3000000000"},
      {R"({"dims":[2000000000,2000000000,2000000000],"type":"float32"})",
       "2000000000 x 2000000000 x 2000000000 voxels (the count overflows 64 bits)"},
      {R"({"dims":[2,2,1)", "json: found a syntax error"},
  };
  for (const Case& c : cases) {
    WriteRaw(dir, "bad.raw", c.json, "abcd");
    EXPECT_THAT([&] { LoadScalarVolume(dir / "bad.raw"); },
                ThrowsMessage<InputError>(HasSubstr(c.message)))
        << c.json;
    EXPECT_THAT([&] { LoadScalarVolume(dir / "bad.raw"); },
                ThrowsMessage<InputError>(HasSubstr("bad.raw.json: ")))
        << c.json;
  }
}

TEST(RawReader, RejectsWrongDataSizeAndLimits) {
  TempDir dir;
  WriteRaw(dir, "t.raw", R"({"dims":[4,4,4],"type":"uint16"})", std::string(100, 'x'));
  EXPECT_THAT([&] { LoadScalarVolume(dir / "t.raw"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "t.raw: data: found 100 bytes, expected 128 bytes (dims 4 x 4 x 4 x 2-byte "
                  "uint16)")));
  WriteRaw(dir, "l.raw", R"({"dims":[4,4,4],"type":"uint8"})", std::string(65, 'x'));
  EXPECT_THAT([&] { LoadScalarVolume(dir / "l.raw"); },
              ThrowsMessage<InputError>(HasSubstr("l.raw: data: found 65 bytes, expected 64")));
  WriteRaw(dir, "m.raw", R"({"dims":[4,4,4],"type":"uint8"})", std::string(64, 'x'));
  VolumeLoadOptions small;
  small.limits.max_volume_bytes = 63;
  EXPECT_THAT([&] { LoadScalarVolume(dir / "m.raw", small); },
              ThrowsMessage<InputError>(HasSubstr("at most SUPERZ_MAX_VOLUME_BYTES = 63 bytes")));
  EXPECT_NO_THROW(LoadScalarVolume(dir / "m.raw"));
}

TEST(RawReader, RejectsNegativeLabels) {
  TempDir dir;
  WriteRaw(dir, "n.raw", R"({"dims":[2,1,1],"type":"int16"})", std::string("\x01\x00\xff\xff", 4));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "n.raw"); },
              ThrowsMessage<InputError>(
                  HasSubstr("n.raw: value: found label -1 at voxel (1, 0, 0), expected labels")));
}

TEST(RawReader, DeeplyNestedSidecarsAreRefusedBeforeParsing) {
  TempDir dir;
  // nlohmann's parser and dump recurse per level: 100,000 levels overflowed the stack.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  WriteRaw(dir, "deep.raw", deep, std::string(8, '\0'));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "deep.raw"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "deep.raw.json: json: found nesting deeper than 64 levels at line 1, column 65, "
                  "expected at most SUPERZ_MAX_NESTING_DEPTH = 64 levels")));
  WriteRaw(dir, "ok.raw", R"({"dims":[2,2,2],"type":"uint8","x":[[[[[[[[1]]]]]]]]})",
           std::string(8, '\1'));
  EXPECT_EQ(LoadLabelVolume(dir / "ok.raw").labels()[7], 1);
}

}  // namespace
}  // namespace superz
