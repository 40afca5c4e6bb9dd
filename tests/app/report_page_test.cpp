// The report page in a real browser: headless Chromium (the Debian package chromium, which
// tools/setup.sh installs) loads index.html from a small sweep; the page must need nothing beside
// it and its screenshot must show the figures. Without chromium the tests fail: they must not
// pass unseen.

#include <gmock/gmock.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "app/plot.h"
#include "app/report.h"
#include "app/report_figures.h"
#include "superz/render/image.h"
#include "superz/render/srgb.h"
#include "tests/support/read_file.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

constexpr int kWindowWidth = 1280, kWindowHeight = 4000;

// Runs a shell command, at most two minutes; its exit status.
int RunShell(const std::string& command) { return std::system(("timeout 120 " + command).c_str()); }

class ReportPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("report_page");
    std::ofstream(*dir_ / "scene.toml") << testing::SmallKneeScene(32);
    const SceneModel scene = LoadScene(ParseSceneFile(*dir_ / "scene.toml"));
    ReportOptions options;
    options.deltas = {0, 1};
    options.transparencies = {0.5, 1};
    options.composite_repeats = 1;
    const ReportResult result = RunReport(scene, options);
    WriteReport(*dir_ / "report", scene, result, "test box");
    ids_ = new std::vector<std::string>;
    for (const ReportFigure& f : MakeReportFigures(result)) ids_->push_back(f.id);
    has_chromium_ = std::system("command -v chromium > /dev/null 2>&1") == 0;
  }
  static void TearDownTestSuite() {
    delete ids_;
    delete dir_;
  }
  void SetUp() override {
    ASSERT_TRUE(has_chromium_)
        << "chromium is not on PATH; tools/setup.sh installs it (Debian package chromium)";
  }
  // Chromium's command line for the page, with a profile of its own so that runs beside it do
  // not share one.
  static std::string Chromium(const std::string& what) {
    return "chromium --headless --disable-gpu --no-sandbox --hide-scrollbars --user-data-dir=" +
           (*dir_ / ("profile_" + what)).string() + " ";
  }
  static std::string PageUrl() { return "file://" + (*dir_ / "report" / "index.html").string(); }

  static testing::TempDir* dir_;
  static std::vector<std::string>* ids_;
  static bool has_chromium_;
};
testing::TempDir* ReportPage::dir_ = nullptr;
std::vector<std::string>* ReportPage::ids_ = nullptr;
bool ReportPage::has_chromium_ = false;

TEST_F(ReportPage, LoadsEveryFigureFromInsideThePage) {
  const fs::path dom = *dir_ / "dom.html";
  ASSERT_EQ(RunShell(Chromium("dom") + "--dump-dom " + PageUrl() + " > " + dom.string() + " 2> " +
                     (*dir_ / "dom.log").string()),
            0)
      << testing::ReadFile(*dir_ / "dom.log");
  const std::string page = testing::ReadFile(dom);
  ASSERT_THAT(page, HasSubstr("</html>"));
  ASSERT_GE(ids_->size(), 10u);
  for (const std::string& id : *ids_) EXPECT_THAT(page, HasSubstr("<figure id=\"" + id + "\">"));

  // Every resource the page names is inside it. (The serialized DOM quotes every attribute
  // with '"'; std::regex would overflow the stack on a megabyte of data: URIs.)
  int images = 0, links = 0;
  for (const std::string attribute : {"src", "href"})
    for (std::size_t at = page.find(" " + attribute + "="); at != std::string::npos;
         at = page.find(" " + attribute + "=", at + 1)) {
      const std::size_t open = at + attribute.size() + 2;
      ASSERT_EQ(page[open], '"') << page.substr(at, 40);
      const std::string value = page.substr(open + 1, page.find('"', open + 1) - open - 1);
      EXPECT_THAT(value, StartsWith("data:")) << attribute << "=\"" << value.substr(0, 80) << "\"";
      (attribute == "src" ? images : links) += 1;
    }
  EXPECT_EQ(images, int(ids_->size()));
  EXPECT_EQ(links, 1) << "report.csv";
  EXPECT_THAT(page, Not(HasSubstr("<link")));
  EXPECT_THAT(page, Not(HasSubstr("url(")));
}

TEST_F(ReportPage, ScreenshotShowsThePlotsAndPictures) {
  const fs::path shot = *dir_ / "shot.png";
  ASSERT_EQ(RunShell(Chromium("shot") + "--window-size=" + std::to_string(kWindowWidth) + "," +
                     std::to_string(kWindowHeight) + " --screenshot=" + shot.string() + " " +
                     PageUrl() + " > " + (*dir_ / "shot.log").string() + " 2>&1"),
            0)
      << testing::ReadFile(*dir_ / "shot.log");
  const Image image = ReadImage(shot);
  ASSERT_EQ(image.width, kWindowWidth);
  ASSERT_EQ(image.height, kWindowHeight);
  // Pixels off the white background, and pixels of the figures' own colours: the first series'
  // blue (the plots) and the heat map's lowest colour (error maps and surfaces), which a broken
  // image would not show.
  int ink = 0, series = 0, heat = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float* p = image.pixel(x, y);
      const Eigen::Vector3f c(float(LinearToSrgb(p[0])), float(LinearToSrgb(p[1])),
                              float(LinearToSrgb(p[2])));
      ink += c.minCoeff() < 0.9f;
      series += (c - PlotSeriesColor(0)).cwiseAbs().maxCoeff() < 0.03f;
      heat += (c - HeatMapColor(0)).cwiseAbs().maxCoeff() < 0.03f;
    }
  EXPECT_GT(ink, image.width * image.height / 20);
  EXPECT_GT(series, 100);
  EXPECT_GT(heat, 1000);
}

}  // namespace
}  // namespace superz
