#pragma once
// A run's folder (issue 16): a run writes into a fresh one (missing or empty), so that every
// file in it is this run's: re-running into a folder with a longer earlier run's frames would
// leave its stale frames beside the new ones. `force` replaces an earlier run: the files a run
// writes (and nothing else) are removed first. A folder that holds anything else is refused even
// with `force`, naming what it holds, and nothing is removed: superz never deletes a file it did
// not write.

#include <filesystem>
#include <string>

namespace superz {

/** Whether `relative`, a path inside a run's folder, names a file a run writes: frames.csv,
 * haptics.csv, summary.json, last_frame.png, preview.gif, contact_sheet.png, preview.mp4,
 * frames/frame_NNNNN.png, or an OutputFile
 * temporary (base/output_file.h) left by a killed run, at the top or in frames/. */
bool IsRunOutput(const std::filesystem::path& relative);

/** Makes `dir` ready for a run, before any work: creates it when missing; refuses a non-empty
 * one unless `force`, which then removes an earlier run's files (IsRunOutput) and refuses
 * anything else; checks that a file can be created there. Throws InputError naming the folder,
 * what it found and what to do (`flag` is the option that gave the folder, e.g. "--out"). */
void PrepareRunFolder(const std::filesystem::path& dir, bool force, const std::string& flag);

}  // namespace superz
