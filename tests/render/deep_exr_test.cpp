#include "superz/render/deep_exr.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "superz/base/check.h"
#include "superz/render/compositor.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/read_file.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

const testing::TempDir& TempDir() { return testing::ProgramTempDir(); }

TEST(DeepExr, RoundTripIsExact) {
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 20);
  for (bool moments : {true, false}) {  // the six moment channels only when the lists have them
    RenderSettings st;
    st.delta = 0.1;
    st.color_moment = moments;
    const SuperZBuffer a = SuperZBuilder(camera, st).Build(mats);
    ASSERT_GT(a.num_segments(), 0u);
    const auto path = TempDir() / "buffer.exr";
    WriteDeepExr(path, a, LooksOf(mats));
    const SuperZBuffer b = ReadDeepExr(path);
    EXPECT_EQ(b.width, a.width);
    EXPECT_EQ(b.height, a.height);
    EXPECT_EQ(b.step, a.step);
    EXPECT_EQ(b.offset, a.offset);
    EXPECT_EQ(b.z_front, a.z_front);
    EXPECT_EQ(b.z_back, a.z_back);
    EXPECT_EQ(b.tau, a.tau);
    EXPECT_EQ(b.shade_diffuse, a.shade_diffuse);
    EXPECT_EQ(b.shade_specular, a.shade_specular);
    EXPECT_EQ(b.material, a.material);
    EXPECT_EQ(b.count, a.count);
    EXPECT_EQ(b.material_rects, a.material_rects);
    EXPECT_EQ(b.shade_moments, moments);
    EXPECT_EQ(b.moment, a.moment);
    EXPECT_EQ(b.moment.size(), moments ? a.num_segments() : 0u);
  }
}

TEST(DeepExr, StandardChannelsOnlyImportAsGreyMaterial) {
  // A deep file other tools would write: Z, ZBack, premultiplied RGBA only.
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  mats[0].color = mats[1].color = {0.5f, 0.5f, 0.5f};
  const Camera camera = testing::CubeCamera(24.0, 12);
  RenderSettings st;
  const SuperZBuffer a = SuperZBuilder(camera, st).Build(mats);
  std::vector<MaterialLook> looks = LooksOf(mats);
  for (MaterialLook& l : looks) l.specular_color = {0.5f, 0.5f, 0.5f};
  const auto path = TempDir() / "standard.exr";
  DeepExrOptions options;
  options.superz_channels = false;
  WriteDeepExr(path, a, looks, options);
  const SuperZBuffer b = ReadDeepExr(path);
  ASSERT_EQ(b.offset, a.offset);
  EXPECT_EQ(b.z_front, a.z_front);
  EXPECT_EQ(b.z_back, a.z_back);
  ASSERT_EQ(b.material_rects.size(), 1u);
  for (std::size_t i = 0; i < a.num_segments(); ++i) {
    EXPECT_EQ(b.material[i], 0);
    EXPECT_NEAR(b.tau[i], a.tau[i], 1e-4 * (1 + a.tau[i]));
  }
  // Grey material 0 with colour 1 composites like the original grey scene.
  Compositor c;
  Image ia, ib;
  c.Composite(a, looks, st, ia);
  std::vector<MaterialLook> grey(1);
  grey[0].color = {1, 1, 1};
  c.Composite(b, grey, st, ib);
  for (std::size_t i = 0; i < ia.rgba.size(); ++i) EXPECT_NEAR(ia.rgba[i], ib.rgba[i], 1e-4);
}

TEST(DeepExr, MissingFileIsAnInputError) {
  try {
    ReadDeepExr(TempDir() / "none.exr");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("none.exr"));
  }
}

const std::filesystem::path kFuzzFindings =
    std::filesystem::path(SUPERZ_SOURCE_DIR) / "tests/data/fuzz";

// What a header claims is held to the file before OpenEXR allocates it (fuzz/deep_exr_fuzz found
// an attribute claiming 1.3 GB in a small file take 1.3 GB).
TEST(DeepExr, HeadersClaimingMoreThanTheFileAreRefused) {
  const std::vector<RenderMaterial> mats = testing::TwoBalls();
  const SuperZBuffer a = SuperZBuilder(testing::CubeCamera(24.0, 8), RenderSettings{}).Build(mats);
  const auto good = TempDir() / "good.exr";
  WriteDeepExr(good, a, LooksOf(mats));
  const std::string bytes = testing::ReadFile(good);
  // An attribute's size field: after "NAME\0TYPE\0".
  const auto with = [&](const std::string& attribute, std::size_t at, std::uint32_t value) {
    std::string copy = bytes;
    const std::size_t field = copy.find(attribute) + attribute.size() + at;
    for (int k = 0; k < 4; ++k) copy[field + k] = char((value >> (8 * k)) & 0xff);
    const auto path = TempDir() / "bad.exr";
    testing::WriteBytes(path, copy);
    return path;
  };
  const std::string channels("channels\0chlist\0", 16);
  EXPECT_THAT([&] { ReadDeepExr(with(channels, 0, 1342177280u)); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("bad.exr: OpenEXR header: found ")));
  // The fuzzer's: a channel list whose names run past its stated size, then an attribute of a
  // 1.6 GB claimed size that Imf allocated.
  EXPECT_THAT([&] { ReadDeepExr(kFuzzFindings / "deep_exr_channel_list_past_its_size.exr"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("deep_exr_channel_list_past_its_size.exr: OpenEXR header: found ")));
  // A data window of 2e9 columns (its max.x, after the size and min.x, min.y): an InputError
  // naming the file, not an allocation of 2e9 sample counts.
  const std::string window("dataWindow\0box2i\0", 17);
  EXPECT_THAT([&] { ReadDeepExr(with(window, 12, 2000000000u)); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("bad.exr: ")));
  // superz.materials of 2^31 - 1 (the fuzzer's: 17 GB of material rectangles).
  const std::string count("superz.materials\0int\0", 21);
  EXPECT_THAT([&] { ReadDeepExr(with(count, 4, 2147483647u)); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("bad.exr: superz.materials: found 2147483647, expected 0..65536")));
  std::string cut = bytes.substr(0, 40);  // ends inside an attribute name
  testing::WriteBytes(TempDir() / "cut.exr", cut);
  EXPECT_THAT([&] { ReadDeepExr(TempDir() / "cut.exr"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("cut.exr: OpenEXR header: ")));
  EXPECT_EQ(ReadDeepExr(good).num_segments(), a.num_segments());  // the file itself is fine
}

}  // namespace
}  // namespace superz
