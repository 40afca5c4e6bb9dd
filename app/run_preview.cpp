#include "app/run_preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "superz/base/check.h"
#include "superz/render/output_image.h"

namespace superz {
namespace {

const Eigen::Vector3f kSheetBackground{0.02f, 0.02f, 0.02f};
const Eigen::Vector3f kInk{0.9f, 0.9f, 0.9f};

}  // namespace

ContactSheetLayout SheetLayout(int frames, int width, int height, const RunPreviewOptions& o) {
  ContactSheetLayout l;
  l.columns = std::max(1, std::min(o.sheet_columns, frames));
  l.rows = (std::max(frames, 1) + l.columns - 1) / l.columns;
  l.scale = width > kSheetThumbnailWidth ? double(kSheetThumbnailWidth) / width : 1.0;
  l.cell_width = int(std::lround(width * l.scale));
  l.cell_height = int(std::lround((height + kHudHeight) * l.scale)) + kSheetLabelHeight;
  l.width = l.columns * (l.cell_width + kSheetPad) + kSheetPad;
  l.height = l.rows * (l.cell_height + kSheetPad) + kSheetPad;
  return l;
}

std::vector<long> SheetFrames(long num_frames, int count) {
  std::vector<long> frames;
  if (num_frames <= 0 || count <= 0) return frames;
  if (num_frames <= count || count == 1) {
    for (long f = 0; f < std::min<long>(num_frames, count); ++f) frames.push_back(f);
    return frames;
  }
  for (int i = 0; i < count; ++i)
    frames.push_back(std::lround(double(i) * double(num_frames - 1) / double(count - 1)));
  return frames;
}

RunPreview::RunPreview(const SceneRuntime& runtime, const std::filesystem::path& out_dir,
                       RunPreviewOptions options)
    : runtime_(runtime), out_dir_(out_dir), options_(options), hud_(runtime.materials()) {
  if (options.sheet_frames < 1 || options.sheet_columns < 1)
    throw InputError("run preview: " + std::to_string(options.sheet_frames) + " frames in " +
                     std::to_string(options.sheet_columns) + " columns, expected both >= 1");
  if (const auto& side = runtime.scene().description.side_camera) {
    side_ = std::make_unique<SideView>(runtime, *side);
    std::printf("superz run: side camera: built its lists in %.2f s (%zu segments)\n",
                side_->build_stats().seconds, side_->build_stats().segments);
  }
}

std::vector<HudView> RunPreview::Views(const Image& image, const Image* side) const {
  std::vector<HudView> views{{&image, &runtime_.camera()}};
  if (side_) views.push_back({side, &side_->camera()});
  return views;
}

void RunPreview::Start(long num_frames, double frame_period) {
  const Camera& camera = runtime_.camera();
  const int width = camera.width() + (side_ ? kHudViewGap + side_->camera().width() : 0);
  gif_ = std::make_unique<GifWriter>(preview_file(), width, camera.height() + kHudHeight);
  delay_cs_ = std::max(2, int(std::lround(100.0 * frame_period)));
  sheet_indices_ = SheetFrames(num_frames, options_.sheet_frames);
  const auto ffmpeg = FindOnPath("ffmpeg");
  if (!ffmpeg) {
    std::fprintf(stderr, "superz run: preview.mp4 skipped: ffmpeg is not on PATH\n");
    return;
  }
  try {  // optional: the run goes on without it
    mp4_ = std::make_unique<Mp4Writer>(*ffmpeg, mp4_file(), width, camera.height() + kHudHeight,
                                       1.0 / frame_period);
  } catch (const InputError& e) {
    std::fprintf(stderr, "superz run: warning: preview.mp4 not written: %s\n", e.what());
  }
}

void RunPreview::HapticStep(const HapticRecord& record) { hud_.HapticStep(record); }

void RunPreview::Frame(long frame, double t, const Image& image, const Eigen::Isometry3d& X_WP,
                       const DeviceCounters* counters) {
  SUPERZ_CHECK(gif_ != nullptr, "RunPreview::Frame before Start");
  const FrameHud hud = hud_.Frame(t, X_WP.translation(), counters);
  const Image* side = side_ ? &side_->Render(X_WP) : nullptr;
  const std::vector<HudView> views = Views(image, side);
  PictureCanvas canvas(HudViewsWidth(views), image.height + kHudHeight, {0, 0, 0});
  DrawFramesWithHud(canvas, views, hud);
  const std::vector<std::uint8_t> rgb = canvas.Rgb8();
  gif_->AddFrame(rgb, delay_cs_);
  if (mp4_) mp4_->AddFrame(rgb);
  if (std::binary_search(sheet_indices_.begin(), sheet_indices_.end(), frame))
    sheet_.push_back({image, side ? *side : Image(), hud});
}

void RunPreview::Finish() {
  if (gif_) gif_->Close();
  FinishMp4();
  if (sheet_.empty()) return;
  const Image& first = sheet_.front().image;
  const int width = HudViewsWidth(Views(first, &sheet_.front().side));
  const ContactSheetLayout l = SheetLayout(int(sheet_.size()), width, first.height, options_);
  PictureCanvas sheet(l.width, l.height, kSheetBackground);
  for (std::size_t i = 0; i < sheet_.size(); ++i) {
    const int x = kSheetPad + int(i % l.columns) * (l.cell_width + kSheetPad);
    const int y = kSheetPad + int(i / l.columns) * (l.cell_height + kSheetPad);
    PictureCanvas cell(width, first.height + kHudHeight, {0, 0, 0});
    DrawFramesWithHud(cell, Views(sheet_[i].image, &sheet_[i].side), sheet_[i].hud);
    sheet.DrawImage(cell.ToImage(), x, y, l.scale);
    sheet.Text(x, y + l.cell_height - 5, HudSummary(sheet_[i].hud), 11, kInk);
  }
  WriteOutputImage(sheet_file(), sheet.ToImage());
}

void RunPreview::FinishMp4() {
  if (!mp4_) return;
  const std::string error = mp4_->Close();
  if (error.empty())
    std::printf("superz run: %s (%ld frames, %s)\n", mp4_file().filename().c_str(), mp4_->frames(),
                mp4_->encoder().c_str());
  else
    std::fprintf(stderr, "superz run: warning: %s not written: %s\n", mp4_file().c_str(),
                 error.c_str());
  mp4_.reset();
}

}  // namespace superz
