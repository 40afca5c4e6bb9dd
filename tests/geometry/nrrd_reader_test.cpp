#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <teem/nrrd.h>

#include <sys/stat.h>

#include <cstdlib>

#include "superz/base/check.h"
#include "superz/geometry/volume_io.h"
#include "tests/support/bounded_run.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::RunBounded;
using superz::testing::TempDir;
using superz::testing::WriteBytes;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/** Saves `data` (x fastest) with teem's nrrdSave; spacings or (with `space`) space directions. */
void SaveWithTeem(const std::filesystem::path& path, int type, void* data, std::size_t nx,
                  std::size_t ny, std::size_t nz, const double spacing[3], bool space = false) {
  Nrrd* nrrd = nrrdNew();
  ASSERT_EQ(nrrdWrap_va(nrrd, data, type, 3, nx, ny, nz), 0);
  if (space) {
    ASSERT_EQ(nrrdSpaceSet(nrrd, nrrdSpaceRightAnteriorSuperior), 0);
    for (int a = 0; a < 3; ++a) {
      double dir[NRRD_SPACE_DIM_MAX] = {0, 0, 0};
      dir[a] = spacing[a];
      nrrdSpaceVecCopy(nrrd->axis[a].spaceDirection, dir);
    }
    nrrd->spaceOrigin[0] = -3.0;
    nrrd->spaceOrigin[1] = 4.0;
    nrrd->spaceOrigin[2] = 12.5;
  } else {
    nrrdAxisInfoSet_va(nrrd, nrrdAxisInfoSpacing, spacing[0], spacing[1], spacing[2]);
  }
  const int failed = nrrdSave(path.c_str(), nrrd, nullptr);
  if (failed) {
    char* why = biffGetDone(NRRD);
    ADD_FAILURE() << why;
    std::free(why);
  }
  nrrdNix(nrrd);  // the data stays the caller's
}

TEST(NrrdReader, ReadsTeemFilesWithSpacingsOrSpace) {
  TempDir dir;
  std::vector<std::uint8_t> labels(4 * 3 * 2);
  for (std::size_t n = 0; n < labels.size(); ++n) labels[n] = std::uint8_t(n % 5);
  const double spacing[3] = {0.5, 1.0, 2.5};
  SaveWithTeem(dir / "l.nrrd", nrrdTypeUChar, labels.data(), 4, 3, 2, spacing);
  const VolumeFileInfo info = ReadVolumeInfo(dir / "l.nrrd");
  EXPECT_EQ(info.format, "nrrd");
  EXPECT_EQ(info.data_type, "uint8");
  const LabelVolume loaded = LoadLabelVolume(dir / "l.nrrd");
  EXPECT_EQ(loaded.geometry().dims, Eigen::Vector3i(4, 3, 2));
  EXPECT_TRUE(loaded.geometry().spacing.isApprox(Eigen::Vector3d(0.5, 1.0, 2.5)));
  EXPECT_TRUE(loaded.geometry().origin.isZero());
  EXPECT_EQ(std::vector<std::uint16_t>(labels.begin(), labels.end()), loaded.labels());

  std::vector<float> values = {0.f, 1.f, 2.5f, -4.f, 8.f, 16.f};
  SaveWithTeem(dir / "f.nrrd", nrrdTypeFloat, values.data(), 1, 2, 3, spacing, true);
  const ScalarVolume scalars = LoadScalarVolume(dir / "f.nrrd");
  EXPECT_TRUE(scalars.geometry().spacing.isApprox(Eigen::Vector3d(0.5, 1.0, 2.5)));
  EXPECT_TRUE(scalars.geometry().origin.isApprox(Eigen::Vector3d(-3.0, 4.0, 12.5)));
  EXPECT_EQ(scalars.values(), values);
}

TEST(NrrdReader, ReadsGzipEncoding) {
  if (!nrrdEncodingGzip->available()) GTEST_SKIP() << "teem was built without zlib";
  TempDir dir;
  std::vector<std::int16_t> values(10 * 10 * 10);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::int16_t(n);
  Nrrd* nrrd = nrrdNew();
  // nrrdWrap_va reads its sizes as size_t varargs: int literals leave their upper halves to chance.
  ASSERT_EQ(nrrdWrap_va(nrrd, values.data(), nrrdTypeShort, 3, std::size_t{10}, std::size_t{10},
                        std::size_t{10}),
            0);
  NrrdIoState* nio = nrrdIoStateNew();
  nio->encoding = nrrdEncodingGzip;
  ASSERT_EQ(nrrdSave((dir / "g.nrrd").c_str(), nrrd, nio), 0);
  nrrdIoStateNix(nio);
  nrrdNix(nrrd);
  const LabelVolume loaded = LoadLabelVolume(dir / "g.nrrd");
  EXPECT_EQ(loaded.bits_per_label(), 16);
  EXPECT_EQ(loaded.at(9, 9, 9), 999);
}

TEST(NrrdReader, ObliqueLpsFilePutsAVoxelWhereSlicerDoes) {
  TempDir dir;
  // A 3 x 3 x 2 grid in LPS turned 45° about the superior axis, label 9 at voxel (2, 1, 1).
  std::string data(18, '\0');
  data[(1 * 3 + 1) * 3 + 2] = 9;
  WriteBytes(dir / "oblique.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 3 2\nspace: left-posterior-superior\n"
             "space directions: (1.0606601717798212,1.0606601717798212,0) "
             "(-0.70710678118654757,0.70710678118654757,0) (0,0,2.5)\n"
             "space origin: (10,20,-5)\nencoding: raw\n\n" +
                 data);
  const LabelVolume loaded = LoadLabelVolume(dir / "oblique.nrrd");
  const GridGeometry& g = loaded.geometry();
  // By hand in LPS: origin + 2·i + 1·j + 1·k; Slicer shows RAS, x and y negated.
  const Eigen::Vector3d lps =
      Eigen::Vector3d(10, 20, -5) + 2 * Eigen::Vector3d(1.0606601717798212, 1.0606601717798212, 0) +
      Eigen::Vector3d(-0.70710678118654757, 0.70710678118654757, 0) + Eigen::Vector3d(0, 0, 2.5);
  const Eigen::Vector3d ras(-lps.x(), -lps.y(), lps.z());
  EXPECT_TRUE(g.VoxelCentre(2, 1, 1).isApprox(ras, 1e-9)) << g.VoxelCentre(2, 1, 1);
  EXPECT_TRUE(g.spacing.isApprox(Eigen::Vector3d(1.5, 1, 2.5), 1e-9)) << g.spacing;
  const Eigen::Vector3i voxel = g.ToIndex(ras).array().round().cast<int>();
  EXPECT_EQ(loaded.at(voxel.x(), voxel.y(), voxel.z()), 9);
  EXPECT_TRUE(g.origin.isApprox(Eigen::Vector3d(-10, -20, -5)));
  // The same grid stated in RAS (the LPS numbers with x and y negated) is the same grid.
  WriteBytes(dir / "ras.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 3 2\nspace: RAS\n"
             "space directions: (-1.0606601717798212,-1.0606601717798212,0) "
             "(0.70710678118654757,-0.70710678118654757,0) (0,0,2.5)\n"
             "space origin: (-10,-20,-5)\nencoding: raw\n\n" +
                 data);
  EXPECT_TRUE(
      LoadLabelVolume(dir / "ras.nrrd").geometry().VoxelCentre(2, 1, 1).isApprox(ras, 1e-9));
}

TEST(NrrdReader, RefusesSpacesAndDirectionsItCannotHonour) {
  TempDir dir;
  WriteBytes(dir / "scanner.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nspace: scanner-xyz\n"
             "space directions: (1,0,0) (0,1,0) (0,0,1)\nencoding: raw\n\n\x01");
  EXPECT_THAT([&] { LoadLabelVolume(dir / "scanner.nrrd"); },
              ThrowsMessage<InputError>(AllOf(HasSubstr("scanner.nrrd: space: found 'scanner-xyz'"),
                                              HasSubstr("left-posterior-superior (LPS)"))));
  WriteBytes(dir / "skew.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nspace: LPS\n"
             "space directions: (2,0,0) (1,1,0) (0,0,1)\nencoding: raw\n\n\x01");
  EXPECT_THAT([&] { LoadLabelVolume(dir / "skew.nrrd"); },
              ThrowsMessage<InputError>(AllOf(
                  HasSubstr("skew.nrrd: space directions: found the direction [[-1, -0.707107, 0], "
                            "[0, -0.707107, 0], [0, 0, 1]] (its columns are not orthonormal"),
                  HasSubstr("expected an orthonormal direction matrix"))));
}

TEST(NrrdReader, ReadsThreeDimensionalSegNrrdAsLabels) {
  TempDir dir;
  WriteBytes(dir / "s.seg.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nkinds: domain domain domain\n"
             "encoding: raw\nSegment0_LabelValue:=1\nSegment1_LabelValue:=4\n\n" +
                 std::string("\x00\x01\x04\x01", 4));
  const LabelVolume loaded = LoadLabelVolume(dir / "s.seg.nrrd");
  EXPECT_EQ(loaded.labels(), (std::vector<std::uint16_t>{0, 1, 4, 1}));
}

TEST(NrrdReader, SegNrrdSegmentsCarryNamesAndColours) {
  TempDir dir;
  WriteBytes(dir / "named.seg.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 1\nkinds: domain domain domain\n"
             "encoding: raw\nSegment0_Name:=femur\nSegment0_Color:=0.9 0.8 0.7\n"
             "Segment0_LabelValue:=1\nSegment0_Layer:=0\nSegment1_Name:=tibia bone\n"
             "Segment1_Color:=0.2 0.4 0.6\nSegment1_LabelValue:=4\nSegment1_Layer:=0\n\n" +
                 std::string("\x00\x01\x04\x01", 4));
  const VolumeFileInfo info = ReadVolumeInfo(dir / "named.seg.nrrd");
  ASSERT_EQ(info.segments.size(), 2u);
  EXPECT_EQ(info.segments[0].label, 1);
  EXPECT_EQ(info.segments[0].name, "femur");
  ASSERT_TRUE(info.segments[0].color.has_value());
  EXPECT_TRUE(info.segments[0].color->isApprox(Eigen::Vector3f(0.9f, 0.8f, 0.7f)));
  EXPECT_EQ(info.segments[1].label, 4);
  EXPECT_EQ(info.segments[1].name, "tibia bone");
  EXPECT_TRUE(info.segments[1].color->isApprox(Eigen::Vector3f(0.2f, 0.4f, 0.6f)));
  WriteBytes(dir / "bad.seg.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"
             "Segment0_Name:=a\nSegment0_Color:=0.9 red 0.7\n\n\x01");
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "bad.seg.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "bad.seg.nrrd: Segment0_Color: found '0.9 red 0.7', expected three numbers")));
}

TEST(NrrdReader, TurnsSegmentLayersIntoLabels) {
  TempDir dir;
  // Two layers of a 3 x 1 x 1 grid, layer axis first. Layer 0 holds segments 0 (value 1) and
  // 1 (value 2); layer 1 holds segment 2 (value 1), overlapping segment 0 at voxel 2.
  const std::string data =
      std::string("\x01\x00", 2) + std::string("\x02\x00", 2) + std::string("\x01\x01", 2);
  WriteBytes(dir / "layers.seg.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 3 1 1\n"
             "kinds: list domain domain domain\nspace: right-anterior-superior\n"
             "space directions: none (0.5,0,0) (0,0.5,0) (0,0,0.5)\nspace origin: (0,0,0)\n"
             "encoding: raw\nSegment0_Layer:=0\nSegment0_LabelValue:=1\nSegment1_Layer:=0\n"
             "Segment1_LabelValue:=2\nSegment2_Layer:=1\nSegment2_LabelValue:=1\n\n" +
                 data);
  const LabelVolume loaded = LoadLabelVolume(dir / "layers.seg.nrrd");
  EXPECT_EQ(loaded.geometry().dims, Eigen::Vector3i(3, 1, 1));
  EXPECT_TRUE(loaded.geometry().spacing.isApprox(Eigen::Vector3d::Constant(0.5)));
  EXPECT_EQ(loaded.bits_per_label(), 8);
  EXPECT_EQ(loaded.labels(), (std::vector<std::uint16_t>{1, 2, 3}));

  // Without Segment keys each layer is one label.
  WriteBytes(dir / "plain.seg.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 3 1 1\n"
             "kinds: list domain domain domain\nencoding: raw\n\n" +
                 std::string("\x00\x00", 2) + std::string("\x01\x00", 2) +
                 std::string("\x00\x07", 2));
  EXPECT_EQ(LoadLabelVolume(dir / "plain.seg.nrrd").labels(),
            (std::vector<std::uint16_t>{0, 1, 2}));
  // A 4-D file that is not a segmentation is rejected.
  WriteBytes(dir / "four.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 3 1 1\n"
             "kinds: list domain domain domain\nencoding: raw\n\n" +
                 std::string(6, '\0'));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "four.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr("four.nrrd: dimension: found 4, expected 3")));
}

TEST(NrrdReader, RejectsMissingFileWrongMagicAndTruncation) {
  TempDir dir;
  EXPECT_THAT([&] { LoadLabelVolume(dir / "no.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr("no.nrrd: file: found no such file")));
  WriteBytes(dir / "m.nrrd", "NRRX0004\ntype: uchar\n");
  EXPECT_THAT(
      [&] { LoadLabelVolume(dir / "m.nrrd"); },
      ThrowsMessage<InputError>(HasSubstr("m.nrrd: magic: found 'NRRX0004', expected 'NRRD000X'")));
  WriteBytes(dir / "t.nrrd",
             "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: "
             "little\n\n" +
                 std::string(100, 'a'));
  EXPECT_EQ(ReadVolumeInfo(dir / "t.nrrd").geometry.dims, Eigen::Vector3i(4, 4, 4));
  try {
    LoadScalarVolume(dir / "t.nrrd");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t.nrrd: data: found voxel data teem cannot read"));
    EXPECT_THAT(e.what(), HasSubstr("expected as many voxels as the header's sizes"));
  }
}

TEST(NrrdReader, RejectsBadHeaders) {
  TempDir dir;
  WriteBytes(dir / "ll.nrrd",
             "NRRD0004\ntype: long long\ndimension: 3\nsizes: 1 1 1\n"
             "encoding: raw\nendian: little\n\n" +
                 std::string(8, '\0'));
  EXPECT_THAT([&] { LoadScalarVolume(dir / "ll.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "ll.nrrd: type: found 'long long int', expected a supported voxel type")));
  WriteBytes(dir / "2d.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n"
             "abcd");
  EXPECT_THAT([&] { LoadScalarVolume(dir / "2d.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr("2d.nrrd: dimension: found 2, expected 3")));
  WriteBytes(dir / "sp.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\n"
             "spacings: 1 -2 1\nencoding: raw\n\nx");
  EXPECT_THAT([&] { LoadScalarVolume(dir / "sp.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "sp.nrrd: spacings: found 1 -2 1, expected three finite spacings > 0")));
  WriteBytes(dir / "sd.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1 1 1\n"
             "space: right-anterior-superior\n"
             "space directions: (1,0,0) (0,0,0) (0,0,1)\nencoding: raw\n\nx");
  EXPECT_THAT([&] { LoadScalarVolume(dir / "sd.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "sd.nrrd: space directions (lengths): found 1 0 1, expected three finite")));
  WriteBytes(dir / "big.nrrd",
             "NRRD0004\ntype: float\ndimension: 3\nsizes: 100 100 100\n"
             "encoding: raw\nendian: little\n\n");
  VolumeLoadOptions small;
  small.limits.max_volume_bytes = 1000;
  EXPECT_THAT([&] { LoadScalarVolume(dir / "big.nrrd", small); },
              ThrowsMessage<InputError>(HasSubstr(
                  "big.nrrd: sizes: found 100 x 100 x 100 voxels of 4 bytes = 4000000 bytes, "
                  "expected a payload of at most SUPERZ_MAX_VOLUME_BYTES = 1000 bytes")));
}

TEST(NrrdReader, AcceptsThirtyTwoBitLabelsThatFitSixteenBits) {
  TempDir dir;
  std::vector<std::int32_t> values = {0, 65535, 7, 1};
  const double spacing[3] = {1, 1, 1};
  SaveWithTeem(dir / "i.nrrd", nrrdTypeInt, values.data(), 4, 1, 1, spacing);
  const LabelVolume labels = LoadLabelVolume(dir / "i.nrrd");
  EXPECT_EQ(labels.bits_per_label(), 16);
  EXPECT_EQ(labels.labels(), (std::vector<std::uint16_t>{0, 65535, 7, 1}));
  std::vector<std::uint32_t> big = {0, 70000};
  SaveWithTeem(dir / "u.nrrd", nrrdTypeUInt, big.data(), 1, 2, 1, spacing);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "u.nrrd"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "u.nrrd: value: found label 70000 at voxel (0, 1, 0), expected labels between 0 "
                  "and 65535")));
  EXPECT_FLOAT_EQ(LoadScalarVolume(dir / "u.nrrd").at(0, 1, 0), 70000.0f);
}

TEST(NrrdReader, RejectsNegativeLabels) {
  TempDir dir;
  std::vector<std::int16_t> values = {0, 5, -2, 1};
  const double spacing[3] = {1, 1, 1};
  SaveWithTeem(dir / "n.nrrd", nrrdTypeShort, values.data(), 2, 1, 2, spacing);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "n.nrrd"); },
              ThrowsMessage<InputError>(
                  HasSubstr("n.nrrd: value: found label -2 at voxel (0, 0, 1), expected labels")));
}

std::string DetachedHeader(const std::string& data_file) {
  return "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: " +
         data_file + "\n";
}

TEST(NrrdReader, DetachedDataFilesStayInTheHeadersFolder) {
  TempDir dir;
  std::filesystem::create_directories(dir / "scan" / "sub");
  const std::string voxels = {1, 2, 3, 4, 5, 6, 7, 8};
  WriteBytes(dir / "outside.raw", voxels);
  WriteBytes(dir / "scan" / "sub" / "inside.raw", voxels);
  WriteBytes(dir / "scan" / "in.nhdr", DetachedHeader("sub/inside.raw"));
  EXPECT_EQ(LoadLabelVolume(dir / "scan" / "in.nhdr").labels()[7], 8);

  WriteBytes(dir / "scan" / "up.nhdr", DetachedHeader("../outside.raw"));
  WriteBytes(dir / "scan" / "abs.nhdr", DetachedHeader((dir / "outside.raw").string()));
  WriteBytes(dir / "scan" / "shadow.nhdr", DetachedHeader("/etc/shadow"));
  WriteBytes(dir / "scan" / "sneak.nhdr", DetachedHeader("sub/../../outside.raw"));
  for (const auto& [header, named] :
       {std::pair<std::string, std::string>{"up.nhdr", "../outside.raw"},
        {"abs.nhdr", (dir / "outside.raw").string()},
        {"shadow.nhdr", "/etc/shadow"},
        {"sneak.nhdr", "sub/../../outside.raw"}}) {
    const std::string& file = header;  // (Clang 14 cannot capture a structured binding)
    EXPECT_THAT(
        [&] { LoadLabelVolume(dir / "scan" / file); },
        ThrowsMessage<InputError>(HasSubstr(
            header + ": data file: found '" + named +
            "', outside the header's folder, expected a data file in " + (dir / "scan").string() +
            " (SUPERZ_ALLOW_OUTSIDE_DATA_FILES=1 allows others)")))
        << header;
  }
  VolumeLoadOptions allow;
  allow.allow_outside_data_files = true;
  EXPECT_EQ(LoadLabelVolume(dir / "scan" / "up.nhdr", allow).labels()[0], 1);
  EXPECT_EQ(LoadLabelVolume(dir / "scan" / "abs.nhdr", allow).labels()[1], 2);
}

TEST(NrrdReader, DataFilesMustBeRegularAndLongEnough) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "pipe.raw").c_str(), 0600), 0);
  WriteBytes(dir / "fifo.nhdr", DetachedHeader("pipe.raw"));
  const auto fifo = RunBounded([&] { LoadLabelVolume(dir / "fifo.nhdr"); }, 5.0);
  ASSERT_TRUE(fifo.finished) << "blocked on the FIFO";
  EXPECT_THAT(fifo.message, HasSubstr("fifo.nhdr: data file: found 'pipe.raw' ("));
  EXPECT_THAT(fifo.message, HasSubstr("found a FIFO (named pipe), expected a data file"));

  VolumeLoadOptions allow;
  allow.allow_outside_data_files = true;
  WriteBytes(dir / "zero.nhdr",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100 100 100\nencoding: raw\n"
             "data file: /dev/zero\n");
  EXPECT_THAT([&] { LoadLabelVolume(dir / "zero.nhdr", allow); },
              ThrowsMessage<InputError>(HasSubstr("found a character device")));

  WriteBytes(dir / "short.raw", std::string(5, '\1'));
  WriteBytes(dir / "short.nhdr", DetachedHeader("short.raw"));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "short.nhdr"); },
              ThrowsMessage<InputError>(
                  HasSubstr("short.nhdr: data: found 5 bytes of raw data, expected 8 bytes")));
}

TEST(NrrdReader, MoreSegmentLayersThanSixteenBitLabelsAreRefused) {
  TempDir dir;
  for (const int layers : {65535, 65536}) {
    const std::string name = "l" + std::to_string(layers) + ".seg.nrrd";
    WriteBytes(dir / name, "NRRD0004\ntype: uchar\ndimension: 4\nsizes: " + std::to_string(layers) +
                               " 1 1 1\nkinds: list domain domain domain\nencoding: raw\n\n" +
                               std::string(std::size_t(layers), '\1'));
    if (layers == 65535) {
      // Every layer set: the last wins, label 65535, no wrap.
      EXPECT_EQ(LoadLabelVolume(dir / name).labels(), std::vector<std::uint16_t>{65535});
    } else {
      EXPECT_THAT([&] { LoadLabelVolume(dir / name); },
                  ThrowsMessage<InputError>(HasSubstr(
                      name + ": sizes: found 65536 segment layers, expected at most 65535")));
    }
  }
}

}  // namespace
}  // namespace superz
