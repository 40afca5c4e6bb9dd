#include "superz/geometry/volume_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "superz/base/check.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::TempDir;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(VolumeIo, RejectsUnknownExtensions) {
  TempDir dir;
  superz::testing::WriteBytes(dir / "x.mha", "abc");
  EXPECT_THAT([&] { LoadLabelVolume(dir / "x.mha"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "x.mha: extension: found 'x.mha', expected one of .inr, .inr.gz, .nii")));
}

TEST(VolumeIo, DispatchesByExtensionCaseInsensitively) {
  TempDir dir;
  GridGeometry g;
  g.dims = Eigen::Vector3i(2, 2, 2);
  const LabelVolume labels(g, {0, 1, 2, 3, 4, 5, 6, 7}, 8);
  SaveNifti(dir / "a.nii.gz", labels);
  std::filesystem::rename(dir / "a.nii.gz", dir / "A.NII.GZ");
  EXPECT_EQ(ReadVolumeInfo(dir / "A.NII.GZ").format, "nifti1");
  EXPECT_EQ(LoadLabelVolume(dir / "A.NII.GZ").labels(), labels.labels());
}

TEST(VolumeIo, ScalarLoadConvertsLabels) {
  TempDir dir;
  GridGeometry g;
  g.dims = Eigen::Vector3i(3, 1, 1);
  SaveNifti(dir / "l.nii", LabelVolume(g, {0, 300, 65535}, 16));
  EXPECT_EQ(LoadScalarVolume(dir / "l.nii").values(), (std::vector<float>{0.f, 300.f, 65535.f}));
}

}  // namespace
}  // namespace superz
