#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <sys/stat.h>

#include <cstring>

#include "superz/base/check.h"
#include "superz/geometry/volume_io.h"
#include "tests/support/bounded_run.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::RunBounded;
using superz::testing::TempDir;
using superz::testing::WriteBytes;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/** An INRIMAGE-4 header of `lines` padded to 256 bytes, then `data`. */
std::string MakeInr(const std::string& lines, const std::string& data, int blocks = 1) {
  std::string header = "#INRIMAGE-4#{\n" + lines;
  const std::string end = "##}\n";
  header.resize(std::size_t(256 * blocks) - end.size(), '\n');
  return header + end + data;
}

void WriteGzip(const std::filesystem::path& path, const std::string& bytes) {
  gzFile file = gzopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  ASSERT_EQ(gzwrite(file, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
  gzclose(file);
}

std::string Bytes(const void* data, std::size_t n) {
  return std::string(static_cast<const char*>(data), n);
}

TEST(InrReader, ReadsEightBitLabelsPlainAndGzipped) {
  TempDir dir;
  std::string data(4 * 3 * 2, '\0');
  for (std::size_t n = 0; n < data.size(); ++n) data[n] = char(n * 7 % 200);
  const std::string file = MakeInr(
      "XDIM=4\nYDIM=3\nZDIM=2\nVDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\nSCALE=2**0\n"
      "CPU=decm\nVX=0.5\nVY=0.75\nVZ=2\n#GEOMETRY=CARTESIAN\n",
      data);
  WriteBytes(dir / "a.inr", file);
  WriteGzip(dir / "a.inr.gz", file);
  for (const char* name : {"a.inr", "a.inr.gz"}) {
    const VolumeFileInfo info = ReadVolumeInfo(dir / name);
    EXPECT_EQ(info.format, "inr");
    EXPECT_EQ(info.data_type, "uint8");
    const LabelVolume labels = LoadLabelVolume(dir / name);
    EXPECT_EQ(labels.geometry().dims, Eigen::Vector3i(4, 3, 2));
    EXPECT_TRUE(labels.geometry().spacing.isApprox(Eigen::Vector3d(0.5, 0.75, 2.0)));
    EXPECT_EQ(labels.bits_per_label(), 8);
    for (std::size_t n = 0; n < data.size(); ++n)
      ASSERT_EQ(labels.labels()[n], std::uint8_t(data[n])) << name << " voxel " << n;
    EXPECT_EQ(labels.at(3, 2, 1), std::uint8_t(data[23]));
  }
}

TEST(InrReader, ReadsBigEndianSixteenBitAndFloats) {
  TempDir dir;
  const std::uint16_t values[2] = {0x0102, 0xA0B0};
  const unsigned char big[4] = {0x01, 0x02, 0xA0, 0xB0};
  WriteBytes(dir / "s.inr", MakeInr("XDIM=2\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=16 "
                                    "bits\nCPU=sun\n",
                                    Bytes(big, 4)));
  const LabelVolume labels = LoadLabelVolume(dir / "s.inr");
  EXPECT_EQ(labels.bits_per_label(), 16);
  EXPECT_EQ(labels.at(0, 0, 0), values[0]);
  EXPECT_EQ(labels.at(1, 0, 0), values[1]);

  const float floats[3] = {1.5f, -2.25f, 1e6f};
  WriteGzip(dir / "f.inr.gz",
            MakeInr("XDIM=1\nYDIM=3\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\nCPU=pc\nTX=5\nTY=-1\n",
                    Bytes(floats, sizeof(floats)), 2));
  const ScalarVolume scalars = LoadScalarVolume(dir / "f.inr.gz");
  EXPECT_EQ(scalars.geometry().dims, Eigen::Vector3i(1, 3, 1));
  EXPECT_TRUE(scalars.geometry().origin.isApprox(Eigen::Vector3d(5, -1, 0)));
  EXPECT_FLOAT_EQ(scalars.at(0, 1, 0), -2.25f);
  EXPECT_FLOAT_EQ(scalars.at(0, 2, 0), 1e6f);
}

TEST(InrReader, RejectsMissingFileAndWrongMagic) {
  TempDir dir;
  EXPECT_THAT([&] { LoadLabelVolume(dir / "none.inr"); },
              ThrowsMessage<InputError>(HasSubstr("none.inr: file: found no such file")));
  std::string file = MakeInr("XDIM=1\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n", "x");
  file.replace(0, 13, "#INRIMAGE-5#{");
  WriteBytes(dir / "m.inr", file);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "m.inr"); },
              ThrowsMessage<InputError>(
                  HasSubstr("m.inr: magic: found '#INRIMAGE-5#{', expected '#INRIMAGE-4#{'")));
  WriteBytes(dir / "short.inr", "#INRIMAGE-4#{\nXDIM=1\n");
  EXPECT_THAT([&] { LoadLabelVolume(dir / "short.inr"); },
              ThrowsMessage<InputError>(HasSubstr("short.inr: header: found 21 bytes")));
}

TEST(InrReader, RejectsTruncatedData) {
  TempDir dir;
  const std::string file =
      MakeInr("XDIM=4\nYDIM=4\nZDIM=4\nTYPE=signed fixed\nPIXSIZE=16 bits\n", std::string(100, 1));
  WriteBytes(dir / "t.inr", file);
  WriteGzip(dir / "t.inr.gz", file);
  for (const char* name : {"t.inr", "t.inr.gz"})
    EXPECT_THAT([&] { LoadScalarVolume(dir / name); },
                ThrowsMessage<InputError>(HasSubstr(std::string(name) +
                                                    ": data: found 100 bytes of voxels, expected "
                                                    "128 bytes as the header says (the ")));
  // The header alone is fine to read.
  EXPECT_EQ(ReadVolumeInfo(dir / "t.inr").geometry.dims, Eigen::Vector3i(4, 4, 4));
}

TEST(InrReader, RejectsUnsupportedVoxelTypes) {
  TempDir dir;
  WriteBytes(dir / "c.inr",
             MakeInr("XDIM=1\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=12 bits\n", "xx"));
  EXPECT_THAT([&] { LoadScalarVolume(dir / "c.inr"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "c.inr: TYPE: found TYPE='unsigned fixed' PIXSIZE='12 bits', expected a "
                  "supported voxel type")));
  WriteBytes(dir / "v.inr", MakeInr("XDIM=1\nYDIM=1\nZDIM=1\nVDIM=3\nTYPE=float\nPIXSIZE=32 bits\n",
                                    std::string(12, '\0')));
  EXPECT_THAT([&] { LoadScalarVolume(dir / "v.inr"); },
              ThrowsMessage<InputError>(HasSubstr("v.inr: VDIM: found 3, expected 1")));
  WriteBytes(dir / "f.inr",
             MakeInr("XDIM=1\nYDIM=1\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\n", std::string(4, 0)));
  EXPECT_THAT(
      [&] { LoadLabelVolume(dir / "f.inr"); },
      ThrowsMessage<InputError>(HasSubstr("f.inr: type: found float32, expected an integer")));
}

TEST(InrReader, RejectsBadDimensions) {
  TempDir dir;
  const std::string type = "TYPE=unsigned fixed\nPIXSIZE=8 bits\n";
  WriteBytes(dir / "o.inr",
             MakeInr("XDIM=2000000000\nYDIM=2000000000\nZDIM=2000000000\n" + type, ""));
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "o.inr"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "o.inr: XDIM/YDIM/ZDIM: found 2000000000 x 2000000000 x 2000000000 voxels (the "
                  "count overflows 64 bits), expected at most SUPERZ_MAX_VOXELS = 536870912 "
                  "voxels")));
  WriteBytes(dir / "n.inr", MakeInr("XDIM=0\nYDIM=2\nZDIM=2\n" + type, ""));
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "n.inr"); },
              ThrowsMessage<InputError>(HasSubstr("n.inr: XDIM/YDIM/ZDIM: found 0 x 2 x 2")));
  WriteBytes(dir / "b.inr", MakeInr("XDIM=100\nYDIM=100\nZDIM=100\n" + type, ""));
  VolumeLoadOptions small;
  small.limits.max_volume_bytes = 999999;
  EXPECT_THAT([&] { LoadLabelVolume(dir / "b.inr", small); },
              ThrowsMessage<InputError>(HasSubstr(
                  "found 100 x 100 x 100 voxels of 1 bytes = 1000000 bytes, expected a payload of "
                  "at most SUPERZ_MAX_VOLUME_BYTES = 999999 bytes")));
  WriteBytes(dir / "x.inr", MakeInr("XDIM=abc\nYDIM=1\nZDIM=1\n" + type, ""));
  EXPECT_THAT(
      [&] { ReadVolumeInfo(dir / "x.inr"); },
      ThrowsMessage<InputError>(HasSubstr("x.inr: XDIM: found 'abc', expected an integer")));
  WriteBytes(dir / "y.inr", MakeInr("XDIM=1\nZDIM=1\n" + type, ""));
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "y.inr"); },
              ThrowsMessage<InputError>(HasSubstr("y.inr: YDIM: found no such field")));
}

TEST(InrReader, RejectsBadSpacing) {
  TempDir dir;
  const std::string head = "XDIM=1\nYDIM=1\nZDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n";
  WriteBytes(dir / "z.inr", MakeInr(head + "VX=1\nVY=0\nVZ=1\n", "a"));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "z.inr"); },
              ThrowsMessage<InputError>(
                  HasSubstr("z.inr: VX/VY/VZ: found 1 0 1, expected three finite spacings > 0")));
  WriteBytes(dir / "i.inr", MakeInr(head + "VX=inf\n", "a"));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "i.inr"); },
              ThrowsMessage<InputError>(HasSubstr("i.inr: VX/VY/VZ: found inf 1 1")));
  WriteBytes(dir / "m.inr", MakeInr(head + "VZ=-2\n", "a"));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "m.inr"); },
              ThrowsMessage<InputError>(HasSubstr("m.inr: VX/VY/VZ: found 1 1 -2")));
}

TEST(InrReader, RejectsNegativeLabels) {
  TempDir dir;
  const std::int8_t values[2] = {3, -1};
  WriteBytes(dir / "n.inr", MakeInr("XDIM=2\nYDIM=1\nZDIM=1\nTYPE=signed fixed\nPIXSIZE=8 bits\n",
                                    Bytes(values, 2)));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "n.inr"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "n.inr: value: found label -1 at voxel (1, 0, 0), expected labels between 0 and "
                  "65535")));
}

constexpr const char* kUint8 = "TYPE=unsigned fixed\nPIXSIZE=8 bits\n";

TEST(InrReader, TruncationIsFoundBeforeAllocating) {
  TempDir dir;
  // 768 bytes claiming 1000^3 voxels: refused from the file's size, in a child whose address
  // space (256 MB) could not hold the 1 GB the header asks for.
  WriteBytes(dir / "t.inr", MakeInr(std::string("XDIM=1000\nYDIM=1000\nZDIM=1000\n") + kUint8,
                                    std::string(512, '\0')));
  VolumeLoadOptions options;
  options.limits.max_voxels = 2'000'000'000;  // past the voxel cap, to reach the size check
  const auto result = RunBounded([&] { LoadLabelVolume(dir / "t.inr", options); }, 20.0, 256 << 20);
  ASSERT_TRUE(result.finished);
  EXPECT_TRUE(result.threw);
  EXPECT_THAT(result.message,
              HasSubstr("t.inr: data: found 512 bytes of voxels, expected 1000000000 bytes as the "
                        "header says (the file is truncated: 768 bytes, 256 of them header)"));
  // At the default caps the header alone is refused.
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "t.inr"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "t.inr: XDIM/YDIM/ZDIM: found 1000 x 1000 x 1000 = 1000000000 voxels, expected "
                  "at most SUPERZ_MAX_VOXELS = 536870912 voxels")));
}

TEST(InrReader, GzipIsCheckedWhileInflating) {
  TempDir dir;
  // A valid 256^3 volume of zeros compresses to ~16 KB; the decompression cap stops it at 1 MB.
  const std::string header = MakeInr(std::string("XDIM=256\nYDIM=256\nZDIM=256\n") + kUint8, "");
  WriteGzip(dir / "z.inr.gz", header + std::string(256 * 256 * 256, '\0'));
  VolumeLoadOptions options;
  options.limits.max_decompressed_bytes = 1 << 20;
  const auto capped =
      RunBounded([&] { LoadLabelVolume(dir / "z.inr.gz", options); }, 20.0, 256 << 20);
  ASSERT_TRUE(capped.finished);
  EXPECT_TRUE(capped.threw);
  EXPECT_THAT(capped.message,
              HasSubstr("z.inr.gz: data: found a gzip stream inflating to more than 1048576 "
                        "bytes, expected at most SUPERZ_MAX_DECOMPRESSED_BYTES = 1048576 bytes"));
  EXPECT_EQ(LoadLabelVolume(dir / "z.inr.gz").labels().size(), 256u * 256u * 256u);

  // A short stream claiming 512^3 = 128 MB: memory grows with what it holds, not the claim.
  WriteGzip(dir / "short.inr.gz", MakeInr(std::string("XDIM=512\nYDIM=512\nZDIM=512\n") + kUint8,
                                          std::string(1000, 'x')));
  const auto truncated =
      RunBounded([&] { LoadLabelVolume(dir / "short.inr.gz"); }, 20.0, 128 << 20);
  ASSERT_TRUE(truncated.finished);
  EXPECT_TRUE(truncated.threw);
  EXPECT_THAT(truncated.message,
              HasSubstr("short.inr.gz: data: found 1000 bytes of voxels, expected 134217728 bytes "
                        "as the header says (the gzip stream is truncated)"));
}

TEST(InrReader, AFifoIsRefusedAtOnce) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "p.inr").c_str(), 0600), 0);
  const auto result = RunBounded([&] { LoadLabelVolume(dir / "p.inr"); }, 5.0);
  ASSERT_TRUE(result.finished) << "blocked on the FIFO";
  EXPECT_THAT(result.message,
              HasSubstr("p.inr: file: found a FIFO (named pipe), expected a volume file"));
}

}  // namespace
}  // namespace superz
