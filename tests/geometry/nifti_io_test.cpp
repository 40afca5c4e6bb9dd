#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nifti2_io.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "superz/base/check.h"
#include "superz/geometry/volume_io.h"
#include "tests/support/bounded_run.h"
#include "tests/support/read_file.h"
#include "tests/support/scratch_mount.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::ReadFile;
using superz::testing::RunBounded;
using superz::testing::TempDir;
using ::testing::AllOf;
using ::testing::HasSubstr;

GridGeometry SmallGrid() {
  GridGeometry g;
  g.dims = Eigen::Vector3i(5, 4, 3);
  g.spacing = Eigen::Vector3d(0.5, 1.25, 2.0);
  g.origin = Eigen::Vector3d(-10.0, 3.5, 7.25);
  return g;
}

void ExpectSameGeometry(const GridGeometry& a, const GridGeometry& b) {
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_TRUE(a.spacing.isApprox(b.spacing, 1e-6)) << a.spacing.transpose();
  EXPECT_TRUE(a.origin.isApprox(b.origin, 1e-6)) << a.origin.transpose();
}

/** A single-file NIfTI whose header niftilib makes (NIfTI-1 or -2); niftilib 3.0.1 cannot write
 * a single-file NIfTI-2 itself, so the header it converts is written here. */
void WriteWithNiftilib(const std::filesystem::path& path, int version, int datatype,
                       const std::int64_t dims[3], const void* data, std::size_t bytes,
                       double slope = 0.0, double inter = 0.0, bool swap = false,
                       const double* pixdim = nullptr) {
  const std::int64_t all[8] = {3, dims[0], dims[1], dims[2], 1, 1, 1, 1};
  nifti_image* image = nifti_make_new_nim(all, datatype, 0);
  ASSERT_NE(image, nullptr);
  ASSERT_EQ(std::size_t(image->nvox) * std::size_t(image->nbyper), bytes);
  const int image_bytes = image->nbyper;
  image->scl_slope = slope;
  image->scl_inter = inter;
  if (pixdim) {  // niftilib writes dx, dy, dz into pixdim[1..3]
    image->dx = image->pixdim[1] = pixdim[0];
    image->dy = image->pixdim[2] = pixdim[1];
    image->dz = image->pixdim[3] = pixdim[2];
  }
  std::string file;
  if (version == 2) {
    nifti_2_header header;
    image->nifti_type = NIFTI_FTYPE_NIFTI2_1;
    ASSERT_EQ(nifti_convert_nim2n2hdr(image, &header), 0);
    header.vox_offset = 544;
    if (swap) swap_nifti_header(&header, 2);
    file.assign(reinterpret_cast<const char*>(&header), sizeof(header));
  } else {
    nifti_1_header header;
    image->nifti_type = NIFTI_FTYPE_NIFTI1_1;
    ASSERT_EQ(nifti_convert_nim2n1hdr(image, &header), 0);
    header.vox_offset = 352;
    if (swap) swap_nifti_header(&header, 1);
    file.assign(reinterpret_cast<const char*>(&header), sizeof(header));
  }
  nifti_image_free(image);
  file.append(4, '\0');  // no extensions
  std::string voxels(static_cast<const char*>(data), bytes);
  if (swap)
    for (std::size_t i = 0; i + std::size_t(image_bytes) <= voxels.size(); i += image_bytes)
      std::reverse(voxels.begin() + i, voxels.begin() + i + image_bytes);
  file += voxels;
  superz::testing::WriteBytes(path, file);
}

LabelVolume TestLabels(int bits) {
  const GridGeometry g = SmallGrid();
  std::vector<std::uint16_t> labels(g.num_voxels());
  for (std::size_t n = 0; n < labels.size(); ++n)
    labels[n] = std::uint16_t(bits == 8 ? (n * 37) % 256 : (n * 2377) % 65536);
  return LabelVolume(g, labels, bits);
}

TEST(NiftiIo, RoundTripsEightBitLabels) {
  TempDir dir;
  for (const char* name : {"l8.nii", "l8.nii.gz"}) {
    const LabelVolume original = TestLabels(8);
    SaveNifti(dir / name, original);
    const VolumeFileInfo info = ReadVolumeInfo(dir / name);
    EXPECT_EQ(info.format, "nifti1");
    EXPECT_EQ(info.data_type, "uint8");
    const LabelVolume loaded = LoadLabelVolume(dir / name);
    ExpectSameGeometry(loaded.geometry(), original.geometry());
    EXPECT_EQ(loaded.bits_per_label(), 8);
    EXPECT_EQ(loaded.labels(), original.labels()) << name;
  }
}

TEST(NiftiIo, RoundTripsSixteenBitLabels) {
  TempDir dir;
  for (const char* name : {"l16.nii", "l16.nii.gz"}) {
    const LabelVolume original = TestLabels(16);
    SaveNifti(dir / name, original);
    EXPECT_EQ(ReadVolumeInfo(dir / name).data_type, "uint16");
    const LabelVolume loaded = LoadLabelVolume(dir / name);
    ExpectSameGeometry(loaded.geometry(), original.geometry());
    EXPECT_EQ(loaded.bits_per_label(), 16);
    EXPECT_EQ(loaded.labels(), original.labels()) << name;
  }
}

TEST(NiftiIo, RoundTripsFloats) {
  TempDir dir;
  const GridGeometry g = SmallGrid();
  std::vector<float> values(g.num_voxels());
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = std::sin(float(n)) * 1e3f - 0.125f;
  const ScalarVolume original(g, values);
  for (const char* name : {"f.nii", "f.nii.gz"}) {
    SaveNifti(dir / name, original);
    EXPECT_EQ(ReadVolumeInfo(dir / name).data_type, "float32");
    const ScalarVolume loaded = LoadScalarVolume(dir / name);
    ExpectSameGeometry(loaded.geometry(), g);
    EXPECT_EQ(loaded.values(), values) << name;
  }
}

TEST(NiftiIo, ReadsNifti2AndAppliesScaling) {
  TempDir dir;
  const std::int64_t dims[3] = {3, 2, 2};
  std::vector<std::int16_t> stored = {0, 1, 2, 3, 4, 5, -6, 7, 8, 9, 10, 11};
  WriteWithNiftilib(dir / "two.nii", 2, DT_INT16, dims, stored.data(), stored.size() * 2, 2.0,
                    -5.0);
  const VolumeFileInfo info = ReadVolumeInfo(dir / "two.nii");
  EXPECT_EQ(info.format, "nifti2");
  EXPECT_EQ(info.data_type, "int16");
  EXPECT_EQ(info.geometry.dims, Eigen::Vector3i(3, 2, 2));
  const ScalarVolume scalars = LoadScalarVolume(dir / "two.nii");
  ASSERT_EQ(scalars.values().size(), stored.size());
  for (std::size_t n = 0; n < stored.size(); ++n)
    EXPECT_FLOAT_EQ(scalars.values()[n], 2.0f * stored[n] - 5.0f);
  EXPECT_FLOAT_EQ(scalars.at(1, 0, 0), -3.0f);
}

TEST(NiftiIo, ReadsByteSwappedFiles) {
  TempDir dir;
  const std::int64_t dims[3] = {2, 2, 1};
  std::vector<std::int16_t> stored = {1, -2, 300, 4000};
  const double pixdim[3] = {0.5, 1.5, 2.0};
  for (int version : {1, 2}) {
    const auto path = dir / ("swapped" + std::to_string(version) + ".nii");
    WriteWithNiftilib(path, version, DT_INT16, dims, stored.data(), stored.size() * 2, 0.0, 0.0,
                      /*swap=*/true, pixdim);
    const ScalarVolume v = LoadScalarVolume(path);
    EXPECT_EQ(v.values(), (std::vector<float>{1, -2, 300, 4000})) << version;
    EXPECT_TRUE(v.geometry().spacing.isApprox(Eigen::Vector3d(0.5, 1.5, 2.0)))
        << v.geometry().spacing.transpose();
  }
}

/** A 4 x 4 x 3 uint8 file written by niftilib with label 7 at voxel (1, 2, 1); `setup` sets its
 * sform or qform. */
template <typename Setup>
void WriteOriented(const std::filesystem::path& path, Setup setup) {
  const std::int64_t all[8] = {3, 4, 4, 3, 1, 1, 1, 1};
  nifti_image* image = nifti_make_new_nim(all, DT_UINT8, 1);
  ASSERT_NE(image, nullptr);
  static_cast<std::uint8_t*>(image->data)[(1 * 4 + 2) * 4 + 1] = 7;
  setup(image);
  ASSERT_EQ(nifti_set_filenames(image, path.c_str(), 0, 1), 0);
  nifti_image_write(image);
  nifti_image_free(image);
}

/** The sform's three rows as given (nifti_make_orthog_dmat44 would orthonormalise them). */
void SetSform(nifti_image* image, const std::array<std::array<double, 4>, 3>& rows) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) image->sto_xyz.m[r][c] = rows[r][c];
  image->sto_xyz.m[3][0] = image->sto_xyz.m[3][1] = image->sto_xyz.m[3][2] = 0.0;
  image->sto_xyz.m[3][3] = 1.0;
}

TEST(NiftiIo, ObliqueSformPutsAVoxelWhereSlicerDoes) {
  TempDir dir;
  // sform = [R(z, 30°) · diag(2, 1, 3) | (12, −4, 2.5)]; a qform that disagrees must not count.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  WriteOriented(dir / "oblique.nii", [&](nifti_image* image) {
    image->sform_code = NIFTI_XFORM_SCANNER_ANAT;
    SetSform(image, {{{2 * c, -s, 0, 12.0}, {2 * s, c, 0, -4.0}, {0, 0, 3, 2.5}}});
    image->qform_code = NIFTI_XFORM_SCANNER_ANAT;
    image->qoffset_x = 100.0;
  });
  const LabelVolume labels = LoadLabelVolume(dir / "oblique.nii");
  const GridGeometry& g = labels.geometry();
  // By hand: (12, −4, 2.5) + 1·2·(c, s, 0) + 2·1·(−s, c, 0) + 1·3·(0, 0, 1), RAS as in Slicer.
  const Eigen::Vector3d expected(12 + 2 * c - 2 * s, -4 + 2 * s + 2 * c, 2.5 + 3);
  EXPECT_TRUE(g.VoxelCentre(1, 2, 1).isApprox(expected, 1e-6)) << g.VoxelCentre(1, 2, 1);
  EXPECT_TRUE(g.spacing.isApprox(Eigen::Vector3d(2, 1, 3), 1e-6)) << g.spacing;
  const Eigen::Vector3i voxel = g.ToIndex(expected).array().round().cast<int>();
  EXPECT_EQ(labels.at(voxel.x(), voxel.y(), voxel.z()), 7);
  // The label's occupancy is 1 at that world point and 1/2 half a voxel (1 mm) along i from it.
  const ScalarVolume ind = LabelIndicator(labels, 7);
  EXPECT_NEAR(ind.Sample(expected), 1.0, 1e-5);
  EXPECT_NEAR(ind.Sample(expected + Eigen::Vector3d(c, s, 0)), 0.5, 1e-5);
}

TEST(NiftiIo, QformWithQfacFlipIsHonouredWithoutSform) {
  TempDir dir;
  // qform: 90° about z (quaternion d = sin 45°), qfac −1 (k reversed), pixdim (1.5, 1, 2).
  WriteOriented(dir / "q.nii", [](nifti_image* image) {
    image->sform_code = 0;
    image->qform_code = NIFTI_XFORM_SCANNER_ANAT;
    image->quatern_b = image->quatern_c = 0.0;
    image->quatern_d = std::sqrt(0.5);
    image->qfac = -1.0;
    image->qoffset_x = 5.0;
    image->qoffset_y = 6.0;
    image->qoffset_z = 7.0;
    image->dx = image->pixdim[1] = 1.5;
    image->dy = image->pixdim[2] = 1.0;
    image->dz = image->pixdim[3] = 2.0;
  });
  const LabelVolume labels = LoadLabelVolume(dir / "q.nii");
  // i → +y, j → −x, k → −z: voxel (1, 2, 1) = (5 − 2, 6 + 1.5, 7 − 2).
  EXPECT_TRUE(labels.geometry().VoxelCentre(1, 2, 1).isApprox(Eigen::Vector3d(3, 7.5, 5), 1e-6))
      << labels.geometry().VoxelCentre(1, 2, 1);
  EXPECT_LT(labels.geometry().direction.determinant(), 0.0);
}

TEST(NiftiIo, ShearedSformIsRefusedNamingTheMatrix) {
  TempDir dir;
  WriteOriented(dir / "shear.nii", [](nifti_image* image) {
    image->sform_code = NIFTI_XFORM_SCANNER_ANAT;
    SetSform(image, {{{1, 0.5, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}});
  });
  try {
    LoadLabelVolume(dir / "shear.nii");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                AllOf(HasSubstr("shear.nii: sform: found the direction [["),
                      HasSubstr("not orthonormal"), HasSubstr("expected an orthonormal")));
  }
}

TEST(NiftiIo, WritesTheDirectionInSformAndQform) {
  TempDir dir;
  GridGeometry g = SmallGrid();
  const double c = std::cos(0.4), s = std::sin(0.4);
  g.direction << 1, 0, 0, 0, c, -s, 0, s, c;  // 0.4 rad about x
  g.direction.col(0) *= -1.0;                 // and i reversed: a flip
  std::vector<std::uint16_t> values(g.num_voxels(), 0);
  values[g.Index(4, 3, 2)] = 2;
  SaveNifti(dir / "turned.nii.gz", LabelVolume(g, values, 8));
  // niftilib reads both transforms back; each is direction · diag(spacing) + origin.
  nifti_image* image = nifti_image_read((dir / "turned.nii.gz").c_str(), 0);
  ASSERT_NE(image, nullptr);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(image->sto_xyz.m[r][k], g.direction(r, k) * g.spacing[k], 1e-5) << r << k;
      EXPECT_NEAR(image->qto_xyz.m[r][k], g.direction(r, k) * g.spacing[k], 1e-5) << r << k;
    }
    EXPECT_NEAR(image->sto_xyz.m[r][3], g.origin[r], 1e-5);
    EXPECT_NEAR(image->qto_xyz.m[r][3], g.origin[r], 1e-5);
  }
  nifti_image_free(image);
  const LabelVolume back = LoadLabelVolume(dir / "turned.nii.gz");
  ExpectSameGeometry(back.geometry(), g);
  EXPECT_TRUE(back.geometry().direction.isApprox(g.direction, 1e-6));
  EXPECT_EQ(back.at(4, 3, 2), 2);
}

TEST(NiftiIo, RejectsMissingFile) {
  TempDir dir;
  try {
    LoadLabelVolume(dir / "absent.nii.gz");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.nii.gz"));
    EXPECT_THAT(e.what(), HasSubstr("no such file"));
  }
}

TEST(NiftiIo, RejectsWrongMagic) {
  TempDir dir;
  SaveNifti(dir / "m.nii", TestLabels(8));
  std::string bytes = ReadFile(dir / "m.nii");
  std::memcpy(&bytes[344], "xy1\0", 4);
  superz::testing::WriteBytes(dir / "m.nii", bytes);
  try {
    ReadVolumeInfo(dir / "m.nii");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("m.nii: magic: found 'xy1', expected 'n+1'"));
  }
  superz::testing::WriteBytes(dir / "s.nii", std::string(400, 'A'));
  EXPECT_THAT([&] { ReadVolumeInfo(dir / "s.nii"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("sizeof_hdr: found 1094795585")));
}

TEST(NiftiIo, RejectsTruncatedData) {
  TempDir dir;
  SaveNifti(dir / "t.nii", TestLabels(16));
  std::string bytes = ReadFile(dir / "t.nii");
  bytes.resize(bytes.size() - 10);
  superz::testing::WriteBytes(dir / "t.nii", bytes);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "t.nii"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("t.nii: data: found 110 bytes of voxels, expected 120 bytes as the "
                            "header says (the file is truncated: 462 bytes, 352 of them header)")));
  // Compressed: a gzip stream cut short.
  SaveNifti(dir / "t.nii.gz", TestLabels(16));
  std::string packed = ReadFile(dir / "t.nii.gz");
  ASSERT_GT(packed.size(), 40u);
  packed.resize(packed.size() - 20);  // the trailer and the end of the deflate stream
  superz::testing::WriteBytes(dir / "t.nii.gz", packed);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "t.nii.gz"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("t.nii.gz: data: found ")));
  // Cut inside the header.
  superz::testing::WriteBytes(dir / "h.nii", bytes.substr(0, 100));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "h.nii"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("h.nii: header: found 100 bytes")));
}

TEST(NiftiIo, RejectsUnsupportedVoxelType) {
  TempDir dir;
  const std::int64_t dims[3] = {2, 2, 1};
  std::vector<float> complex(8, 1.0f);
  WriteWithNiftilib(dir / "c.nii", 1, DT_COMPLEX64, dims, complex.data(), complex.size() * 4);
  EXPECT_THAT([&] { LoadScalarVolume(dir / "c.nii"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("c.nii: datatype: found 32 (COMPLEX64), expected a supported")));
  // Floats are no labels.
  SaveNifti(dir / "f.nii", ScalarVolume(SmallGrid(), std::vector<float>(60, 1.0f)));
  EXPECT_THAT([&] { LoadLabelVolume(dir / "f.nii"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("f.nii: type: found float32, expected an integer voxel type")));
}

TEST(NiftiIo, RejectsBadSpacing) {
  TempDir dir;
  SaveNifti(dir / "p.nii", TestLabels(8));
  const std::string good = ReadFile(dir / "p.nii");
  // pixdim[] is a float[8] at byte 76 of the NIfTI-1 header.
  std::string bytes = good;
  const float zero = 0.0f, nan = std::nanf("");
  std::memcpy(&bytes[76 + 2 * 4], &zero, 4);
  superz::testing::WriteBytes(dir / "p.nii", bytes);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "p.nii"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("p.nii: pixdim[1..3]: found 0.5 0 2, expected three finite")));
  bytes = good;
  std::memcpy(&bytes[76 + 3 * 4], &nan, 4);
  superz::testing::WriteBytes(dir / "p.nii", bytes);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "p.nii"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("pixdim[1..3]: found 0.5 1.25 nan")));
}

TEST(NiftiIo, RejectsNegativeLabels) {
  TempDir dir;
  const std::int64_t dims[3] = {2, 2, 2};
  std::vector<std::int16_t> stored = {0, 1, 2, 3, 4, -7, 6, 7};
  WriteWithNiftilib(dir / "n.nii", 1, DT_INT16, dims, stored.data(), stored.size() * 2);
  EXPECT_THAT([&] { LoadLabelVolume(dir / "n.nii"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "n.nii: value: found label -7 at voxel (1, 0, 1), expected labels between 0")));
  // The same file as scalars is fine.
  EXPECT_FLOAT_EQ(LoadScalarVolume(dir / "n.nii").at(1, 0, 1), -7.0f);
}

TEST(NiftiIo, RejectsPayloadAboveTheVolumeBytesCap) {
  TempDir dir;
  SaveNifti(dir / "big.nii", TestLabels(16));
  VolumeLoadOptions options;
  options.limits.max_volume_bytes = 100;
  EXPECT_THAT([&] { LoadLabelVolume(dir / "big.nii", options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "big.nii: dim[1..3]: found 5 x 4 x 3 voxels of 2 bytes = 120 bytes, expected a "
                  "payload of at most SUPERZ_MAX_VOLUME_BYTES = 100 bytes")));
}

TEST(NiftiIo, SaveRejectsOtherExtensions) {
  TempDir dir;
  EXPECT_THAT([&] { SaveNifti(dir / "x.img", TestLabels(8)); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("x.img: extension: found 'x.img'")));
}

// niftilib writes by file name, past the writer's fault seam, so its full disk is a real one: a
// 64 KiB tmpfs where the test may mount it.
TEST(NiftiIo, SaveOnAFullDiskLeavesNoFileAndSaysSo) {
  TempDir dir;
  const testing::ScratchMount mount(dir.path(), "size=64k");
  if (!mount.mounted()) GTEST_SKIP() << mount.why_not();
  GridGeometry g;
  g.dims = Eigen::Vector3i(64, 64, 64);
  std::vector<std::uint16_t> labels(64 * 64 * 64);
  std::uint32_t state = 12345;  // incompressible labels: gzip cannot fit them in 64 KiB either
  for (std::uint16_t& l : labels) l = std::uint16_t((state = state * 1664525u + 1013904223u) >> 24);
  const LabelVolume volume(g, labels, 8);
  for (const char* name : {"full.nii", "full.nii.gz"}) {
    EXPECT_THAT(
        [&] { SaveNifti(dir / name, volume); },
        ::testing::ThrowsMessage<InputError>(
            AllOf(HasSubstr((dir / name).string() + ": file: found niftilib wrote "),
                  HasSubstr("bytes (is the disk full?), expected a NIfTI-1 file of 262496 bytes"))))
        << name;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << name;
  }
}

// The fuzzer's (fuzz/nifti_fuzz): a NIfTI-2 header whose vox_offset is 3.5e15 and whose
// extension claims 822 MB in a 573-byte file; niftilib allocated the claim before reading.
TEST(NiftiIo, AnExtensionPastTheFileIsRefusedBeforeNiftilibAllocatesIt) {
  const std::filesystem::path file = std::filesystem::path(SUPERZ_SOURCE_DIR) /
                                     "tests/data/fuzz/nifti2_extension_past_the_file.nii";
  EXPECT_THAT([&] { ReadVolumeInfo(file); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("nifti2_extension_past_the_file.nii: extension at byte 544: found ")));
  // A valid extension (esize 32) reads: niftilib writes one into this file.
  TempDir dir;
  SaveNifti(dir / "e.nii", TestLabels(8));
  nifti_image* image = nifti_image_read((dir / "e.nii").c_str(), 1);
  ASSERT_NE(image, nullptr);
  const char text[] = "superz test extension";
  ASSERT_EQ(nifti_add_extension(image, text, int(sizeof text), NIFTI_ECODE_COMMENT), 0);
  nifti_set_iname_offset(image, 1);
  nifti_image_write(image);
  nifti_image_free(image);
  EXPECT_EQ(LoadLabelVolume(dir / "e.nii").labels(), TestLabels(8).labels());
}

TEST(NiftiIo, LoadsTheDebianBrain) {
  const std::filesystem::path brain =
      std::filesystem::path(SUPERZ_SOURCE_DIR) / "scenes/data/cache/brain";
  if (!std::filesystem::is_directory(brain))
    GTEST_SKIP() << brain << " is missing: run scenes/data/fetch_brain.sh";
  ::testing::internal::CaptureStderr();
  const ScalarVolume t1 = LoadScalarVolume(brain / "KmeansTest_T1UCharRaw.nii.gz");
  const LabelVolume seg = LoadLabelVolume(brain / "KmeansTest_T1KmeansPrelimSegmentation.nii.gz");
  ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(t1.geometry().dims, Eigen::Vector3i(128, 128, 62));
  EXPECT_EQ(seg.geometry().dims, Eigen::Vector3i(128, 128, 62));
  EXPECT_TRUE((t1.geometry().spacing.array() > 0).all());
  const auto [lo, hi] = t1.Range();
  EXPECT_GE(lo, 0.0f);
  EXPECT_LE(hi, 255.0f);
  EXPECT_GT(hi, lo);
  const auto counts = seg.LabelCounts();
  EXPECT_GE(counts.size(), 3u);
  EXPECT_LE(counts.size(), 7u);  // background + up to 6 classes
  for (const auto& [label, count] : counts) EXPECT_LE(label, 6);
}

/** A single-file NIfTI header written byte by byte (not by niftilib, which would refuse these),
 * uint8 voxels at vox_offset = header + 4, followed by `data`. */
std::string HandMadeNifti(int version, const std::int64_t dim[8], const std::string& data) {
  const std::size_t header = version == 2 ? 540 : 348;
  std::string bytes(header + 4, '\0');
  auto put = [&](std::size_t at, auto value) { std::memcpy(&bytes[at], &value, sizeof(value)); };
  put(0, std::int32_t(header));
  if (version == 2) {
    std::memcpy(&bytes[4], "n+2\0\r\n\032\n", 8);
    put(12, std::int16_t(DT_UINT8));
    put(14, std::int16_t(8));
    for (int d = 0; d < 8; ++d) put(16 + 8 * d, dim[d]);
    for (int d = 0; d < 8; ++d) put(104 + 8 * d, 1.0);
    put(168, std::int64_t(header + 4));
  } else {
    for (int d = 0; d < 8; ++d) put(40 + 2 * d, std::int16_t(dim[d]));
    put(70, std::int16_t(DT_UINT8));
    put(72, std::int16_t(8));
    for (int d = 0; d < 8; ++d) put(76 + 4 * d, 1.0f);
    put(108, float(header + 4));
    std::memcpy(&bytes[344], "n+1\0", 4);
  }
  return bytes + data;
}

void Write(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(NiftiIo, HandMadeHeadersReadAsWritten) {
  TempDir dir;
  const std::int64_t dim[8] = {3, 2, 2, 2, 1, 1, 1, 1};
  const std::string voxels = {0, 1, 2, 3, 4, 5, 6, 7};
  for (int version : {1, 2}) {
    const auto path = dir / ("ok" + std::to_string(version) + ".nii");
    Write(path, HandMadeNifti(version, dim, voxels));
    const LabelVolume labels = LoadLabelVolume(path);
    EXPECT_EQ(labels.geometry().dims, Eigen::Vector3i(2, 2, 2));
    for (int n = 0; n < 8; ++n) EXPECT_EQ(labels.labels()[std::size_t(n)], n) << version;
  }
}

TEST(NiftiIo, DimensionsAreCheckedBeforeNiftilibConverts) {
  TempDir dir;
  struct Case {
    int version;
    std::int64_t dim[8];
    const char* message;
  };
  const Case cases[] = {
      {2, {100, 2, 2, 2, 1, 1, 1, 1}, "dim[0]: found 100, expected a number of dimensions in 1..7"},
      {2, {-3, 2, 2, 2, 1, 1, 1, 1}, "dim[0]: found -3, expected a number of dimensions in 1..7"},
      {1, {0, 2, 2, 2, 1, 1, 1, 1}, "dim[0]: found 0, expected a number of dimensions in 1..7"},
      {1, {9, 2, 2, 2, 1, 1, 1, 1}, "dim[0]: found 9, expected a number of dimensions in 1..7"},
      {2,
       {3, 2, -5, 2, 1, 1, 1, 1},
       "dim[1..3]: found 2 -5 2, expected sizes between 1 and 2147483647"},
      {1, {3, 2, 0, 2, 1, 1, 1, 1}, "dim[1..3]: found 2 0 2, expected sizes between 1 and"},
      {2, {3, 4000000000, 1, 1, 1, 1, 1, 1}, "dim[1..3]: found 4000000000 1 1, expected sizes"},
      {1,
       {4, 2, 2, 2, 3, 1, 1, 1},
       "dim: found dim[0] = 4 with sizes 2 2 2 3, expected a 3-D volume"},
      {2,
       {3, 2000, 2000, 2000, 1, 1, 1, 1},
       "dim[1..3]: found 2000 x 2000 x 2000 = 8000000000 voxels, expected at most "
       "SUPERZ_MAX_VOXELS = 536870912 voxels"},
  };
  for (const Case& c : cases) {
    const auto path = dir / "bad.nii";
    Write(path, HandMadeNifti(c.version, c.dim, std::string(8, '\0')));
    const auto result = RunBounded([&] { ReadVolumeInfo(path); }, 10.0);
    ASSERT_TRUE(result.finished) << c.message;
    EXPECT_TRUE(result.threw) << result.message;  // a crash reports no message
    EXPECT_THAT(result.message, HasSubstr("bad.nii: " + std::string(c.message)));
  }
}

TEST(NiftiIo, TruncatedVoxelsAreFoundBeforeAllocating) {
  TempDir dir;
  const std::int64_t big[8] = {3, 512, 512, 512, 1, 1, 1, 1};  // 128 MB claimed
  Write(dir / "t.nii", HandMadeNifti(2, big, std::string(1000, 'x')));
  {
    gzFile gz = gzopen((dir / "t.nii.gz").c_str(), "wb");
    const std::string bytes = HandMadeNifti(2, big, std::string(1000, 'x'));
    gzwrite(gz, bytes.data(), unsigned(bytes.size()));
    gzclose(gz);
  }
  const auto plain = RunBounded([&] { LoadLabelVolume(dir / "t.nii"); }, 20.0, 128 << 20);
  ASSERT_TRUE(plain.finished);
  EXPECT_THAT(plain.message,
              HasSubstr("t.nii: data: found 1000 bytes of voxels, expected 134217728 bytes as the "
                        "header says (the file is truncated: 1544 bytes, 544 of them header)"));
  const auto gz = RunBounded([&] { LoadLabelVolume(dir / "t.nii.gz"); }, 20.0, 128 << 20);
  ASSERT_TRUE(gz.finished);
  EXPECT_THAT(gz.message, HasSubstr("t.nii.gz: data: found 1000 bytes of voxels, expected "
                                    "134217728 bytes as the header says (the gzip stream is "
                                    "truncated)"));
}

}  // namespace
}  // namespace superz
