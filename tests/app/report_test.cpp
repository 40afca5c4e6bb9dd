#include "app/report.h"
#include "tests/support/read_file.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

#include <gmock/gmock.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/commands.h"
#include "superz/base/check.h"
#include "superz/render/image.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kScene = testing::SmallKneeScene(48);

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("report_test");
    std::ofstream(*dir_ / "scene.toml") << kScene;
    scene_ = new SceneModel(LoadScene(ParseSceneFile(*dir_ / "scene.toml")));
    ReportOptions options;
    options.quick = true;
    options.composite_repeats = 1;
    result_ = new ReportResult(RunReport(*scene_, options));
    rows_ = &result_->rows;
  }
  static void TearDownTestSuite() {
    delete result_;
    delete scene_;
    delete dir_;
  }
  static const ReportRow& Row(SegmentCriterion c, double delta, CompositeMode mode, double t) {
    for (const ReportRow& r : *rows_)
      if (r.criterion == c && r.delta == delta && r.mode == mode && r.transparency == t) return r;
    ADD_FAILURE() << "no row for delta " << delta << " t " << t;
    return rows_->front();
  }
  static std::string Read(const fs::path& p) { return testing::ReadFile(p); }
  static testing::TempDir* dir_;
  static SceneModel* scene_;
  static ReportResult* result_;
  static std::vector<ReportRow>* rows_;
};
testing::TempDir* ReportTest::dir_ = nullptr;
SceneModel* ReportTest::scene_ = nullptr;
ReportResult* ReportTest::result_ = nullptr;
std::vector<ReportRow>* ReportTest::rows_ = nullptr;

TEST_F(ReportTest, QuickSweepHasEveryCombinationOnce) {
  ASSERT_EQ(rows_->size(), 2u * 3u * 2u * 2u);
  std::set<std::tuple<int, double, int, double>> seen;
  for (const ReportRow& r : *rows_)
    seen.insert({int(r.criterion), r.delta, int(r.mode), r.transparency});
  EXPECT_EQ(seen.size(), rows_->size());
  for (const ReportRow& r : *rows_) {
    EXPECT_GT(r.composite_seconds, 0);
    EXPECT_GT(r.reference_seconds, 0);
    EXPECT_NEAR(r.render_composite_ratio, r.reference_seconds / r.composite_seconds,
                1e-9 * r.render_composite_ratio);
    EXPECT_GT(r.lists.segments, 0u);
  }
}

TEST_F(ReportTest, DeltaZeroReproducesTheReferenceOfEitherMode) {
  for (SegmentCriterion c : {SegmentCriterion::kLinear, SegmentCriterion::kOptical})
    for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper})
      for (double t : {0.5, 1.0}) {
        const ReportRow& r = Row(c, 0.0, mode, t);
        EXPECT_LT(r.errors.mean_opacity, 1e-4) << ToString(mode) << " t " << t;
        EXPECT_GT(r.errors.psnr_db, 40) << ToString(mode) << " t " << t;
      }
}

TEST_F(ReportTest, PaperModeErrsAtPartialTransparencyExactModeDoesNot) {
  // Eq. 11 scales a whole segment's opacity by t, which is wrong for a segment of many samples;
  // scaling optical depth is exact in opacity.
  const ReportRow& paper = Row(SegmentCriterion::kLinear, 1.0, CompositeMode::kPaper, 0.5);
  const ReportRow& exact = Row(SegmentCriterion::kLinear, 1.0, CompositeMode::kExact, 0.5);
  EXPECT_GT(paper.errors.mean_opacity, 10 * exact.errors.mean_opacity + 1e-3);
  EXPECT_LE(exact.errors.mean_opacity, kExactDeltaOneTarget);
  // And in colour, through the segments' colour moments.
  EXPECT_GT(paper.errors.mean_color, 5 * exact.errors.mean_color);
  EXPECT_LE(exact.errors.mean_color, kExactColourTarget);
  EXPECT_TRUE(MeetsExactTargets(exact));
  EXPECT_FALSE(MeetsExactTargets(paper));
}

TEST_F(ReportTest, ListsShrinkWithDeltaAndDoNotDependOnModeOrT) {
  const ReportRow& fine = Row(SegmentCriterion::kLinear, 0.0, CompositeMode::kExact, 1.0);
  const ReportRow& coarse = Row(SegmentCriterion::kLinear, 1.0, CompositeMode::kExact, 1.0);
  EXPECT_GT(fine.lists.segments, 3 * coarse.lists.segments);
  EXPECT_GT(fine.lists.mean_segments, coarse.lists.mean_segments);
  EXPECT_EQ(Row(SegmentCriterion::kLinear, 1.0, CompositeMode::kPaper, 0.5).lists.segments,
            coarse.lists.segments);
}

TEST_F(ReportTest, SamplesAreTheImagesTheirRowsWereMeasuredOn) {
  ASSERT_EQ(result_->samples.size(), 2u);
  std::set<int> modes;
  for (const ReportSample& s : result_->samples) {
    modes.insert(int(s.mode));
    EXPECT_EQ(s.criterion, SegmentCriterion::kLinear);
    EXPECT_EQ(s.delta, 1.0) << "the largest delta";
    EXPECT_EQ(s.transparency, 0.5) << "the t nearest 0.5";
    const ReportRow& row = Row(s.criterion, s.delta, s.mode, s.transparency);
    EXPECT_EQ(CompareImages(s.composite, s.reference).mean_opacity, row.errors.mean_opacity);
    EXPECT_EQ(s.composite.width, scene_->description.camera.width);
  }
  EXPECT_EQ(modes.size(), 2u);
}

TEST(CompareImages, MeasuresOpacityColourAndPsnr) {
  Image a(2, 1), b(2, 1);
  // Pixel 0: alpha 0.5 vs 0.3, red 0.2 vs 0.1; pixel 1 equal.
  a.pixel(0, 0)[3] = 0.5f;
  b.pixel(0, 0)[3] = 0.3f;
  a.pixel(0, 0)[0] = 0.2f;
  b.pixel(0, 0)[0] = 0.1f;
  const ImageErrors e = CompareImages(a, b);
  EXPECT_NEAR(e.mean_opacity, 0.1, 1e-6);
  EXPECT_NEAR(e.max_opacity, 0.2, 1e-6);
  EXPECT_NEAR(e.mean_color, 0.1 / 6, 1e-6);
  EXPECT_NEAR(e.psnr_db, -10 * std::log10(0.01 / 6), 1e-3);
  EXPECT_TRUE(std::isinf(CompareImages(a, a).psnr_db));
  EXPECT_THAT(
      [&] { CompareImages(a, Image(3, 1)); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("image 2x1 against a reference of 3x1")));
}

TEST(ReportOptions, FullAndQuickSweeps) {
  ReportOptions full;
  ASSERT_EQ(ReportDeltas(full).size(), 11u);
  EXPECT_DOUBLE_EQ(ReportDeltas(full)[3], 0.3);
  EXPECT_DOUBLE_EQ(ReportDeltas(full).back(), 1.0);
  ASSERT_EQ(ReportTransparencies(full).size(), 10u);
  EXPECT_DOUBLE_EQ(ReportTransparencies(full).front(), 0.1);
  ReportOptions quick;
  quick.quick = true;
  EXPECT_EQ(ReportDeltas(quick), (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(ReportTransparencies(quick), (std::vector<double>{0.5, 1}));
}

TEST_F(ReportTest, CommandWritesCsvPlotsAndSummary) {
  const fs::path out = *dir_ / "out";
  ASSERT_EQ(ReportCommand({(*dir_ / "scene.toml").string(), "--out", out.string(), "--quick",
                           "--repeats", "1", "--machine", "test box"}),
            0);
  std::istringstream csv(Read(out / "report.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, ReportCsvHeader());
  const auto columns = std::count(line.begin(), line.end(), ',');
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
  }
  EXPECT_EQ(rows, 24);
  const std::vector<std::string> pngs = {"pareto",
                                         "list_size",
                                         "render_composite_ratio",
                                         "error_surface_exact_linear",
                                         "error_surface_exact_optical",
                                         "error_surface_paper_linear",
                                         "error_surface_paper_optical",
                                         "reference_exact",
                                         "composite_exact",
                                         "error_map_exact",
                                         "reference_paper",
                                         "composite_paper",
                                         "error_map_paper"};
  for (const std::string& png : pngs) EXPECT_GT(ReadImage(out / (png + ".png")).width, 0) << png;
  EXPECT_EQ(ReadImage(out / "composite_exact.png").width, 48) << "the scene's camera";
  const std::string summary = Read(out / "summary.md");
  EXPECT_THAT(summary, HasSubstr("test box"));
  EXPECT_THAT(summary, HasSubstr("| linear | 0.5 | exact |"));
  EXPECT_THAT(summary, HasSubstr("Overall: **PASS**"));
  for (const std::string& png : pngs) EXPECT_THAT(summary, HasSubstr("](" + png + ".png)"));
  const std::string page = Read(out / "index.html");
  for (const std::string& png : pngs)
    EXPECT_THAT(page, HasSubstr("<figure id=\"" + png + "\"><img")) << png;
}

TEST_F(ReportTest, CommandChecksItsArguments) {
  EXPECT_EQ(ReportCommand({"--help"}), 0);
  EXPECT_EQ(ReportCommand({(*dir_ / "scene.toml").string()}), 2) << "no --out";
  EXPECT_THAT(
      [&] {
        ReportCommand({(*dir_ / "scene.toml").string(), "--out", (*dir_ / "x").string(), "--set",
                       "render.nonsense=1"});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("nonsense")));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(ReportCommand({(*dir_ / "scene.toml").string(), "--out", (*dir_ / "x").string(),
                           "--repeats", "0"}),
            2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("--repeats: expected an integer in [1, 1000], got '0'"));
}

}  // namespace
}  // namespace superz
