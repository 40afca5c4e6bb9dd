#pragma once
// What `superz run` writes for a person to look at, beside the frames (which stay pure
// composites, the regression material):
//   preview.gif        every frame with the heads-up display (run_hud.h), looping, at the run's
//                      frame rate (GIF delays are whole hundredths of a second, at least two:
//                      runs above 50 Hz play at 50 frames a second)
//   contact_sheet.png  a grid of evenly spaced frames (the first and the last among them), each
//                      with its display, labelled with its time and force
//   preview.mp4        the same frames as H.264 (or MPEG-4) at the frame rate, when an `ffmpeg`
//                      program is on PATH (mp4_writer.h); else a note says it was skipped
// A scene's [preview] side_camera puts its view right of each frame (side_view.h: its own lists,
// cast once when the preview is made).

#include <filesystem>
#include <memory>
#include <vector>

#include "app/gif_writer.h"
#include "app/hud_tracker.h"
#include "app/mp4_writer.h"
#include "app/run_hud.h"
#include "app/side_view.h"
#include "superz/sim/run_observer.h"
#include "superz/sim/scene_runtime.h"

namespace superz {

struct RunPreviewOptions {
  int sheet_frames = 12;  // frames on the contact sheet (all of them when the run has fewer)
  int sheet_columns = 4;
};

/** The contact sheet's grid for `frames` frames of width × height. */
struct ContactSheetLayout {
  int columns = 0, rows = 0;
  int cell_width = 0, cell_height = 0;  // a thumbnail with its display strip and label
  double scale = 1;                     // of a thumbnail against the frame
  int width = 0, height = 0;            // the sheet: kSheetPad around and between the cells
};

constexpr int kSheetPad = 8;
constexpr int kSheetLabelHeight = 18;
/** Thumbnails at most this wide, pixels (a frame as large or smaller is shown 1:1). */
constexpr int kSheetThumbnailWidth = 192;

ContactSheetLayout SheetLayout(int frames, int width, int height, const RunPreviewOptions& o);

/** The frames a sheet of `count` shows out of `num_frames`: round(i (n − 1) / (count − 1)). */
std::vector<long> SheetFrames(long num_frames, int count);

class RunPreview final : public RunObserver {
 public:
  /** Writes into out_dir (which the run creates). `runtime` must outlive the preview. Casts the
   * side view's lists when the scene has a side camera, and says how long that took. */
  RunPreview(const SceneRuntime& runtime, const std::filesystem::path& out_dir,
             RunPreviewOptions options = {});

  void Start(long num_frames, double frame_period) override;
  void HapticStep(const HapticRecord& record) override;
  void Frame(long frame, double t, const Image& image, const Eigen::Isometry3d& X_WP,
             const DeviceCounters* counters) override;
  /** Closes preview.gif and writes contact_sheet.png; throws InputError naming a file on a
   * write error. Then finishes preview.mp4: a failure of ffmpeg is a warning, the other files
   * stay. */
  void Finish();

  std::filesystem::path preview_file() const { return out_dir_ / "preview.gif"; }
  std::filesystem::path sheet_file() const { return out_dir_ / "contact_sheet.png"; }
  std::filesystem::path mp4_file() const { return out_dir_ / "preview.mp4"; }
  /** Null without a side camera. */
  const SideView* side_view() const { return side_.get(); }

 private:
  struct SheetFrame {
    Image image;
    Image side;  // empty without a side view
    FrameHud hud;
  };
  /** The frame's views: the main camera's, then the side camera's when there is one. */
  std::vector<HudView> Views(const Image& image, const Image* side) const;
  void FinishMp4();

  const SceneRuntime& runtime_;
  std::filesystem::path out_dir_;
  RunPreviewOptions options_;
  std::unique_ptr<SideView> side_;  // null without a side camera
  std::unique_ptr<GifWriter> gif_;
  std::unique_ptr<Mp4Writer> mp4_;  // null without ffmpeg
  int delay_cs_ = 2;
  std::vector<long> sheet_indices_;
  std::vector<SheetFrame> sheet_;
  HudTracker hud_;
};

}  // namespace superz
