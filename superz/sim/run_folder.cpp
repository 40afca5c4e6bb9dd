#include "superz/sim/run_folder.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>
#include <system_error>
#include <vector>

#include "superz/base/check.h"
#include "superz/base/output_file.h"

namespace superz {
namespace {

namespace fs = std::filesystem;

// Every name a run writes at the top of its folder (run_outputs.h).
// With the program's preview (app/run_preview.h), which `superz run` writes beside them.
constexpr std::array<std::string_view, 7> kRunFiles = {
    "frames.csv",  "haptics.csv",       "summary.json", "last_frame.png",
    "preview.gif", "contact_sheet.png", "preview.mp4"};
constexpr std::string_view kFramesFolder = "frames";

bool IsTemporary(const std::string& name) { return name.starts_with(kOutputTempPrefix); }

// frame_NNNNN.png: five or more digits (run_outputs.cpp writes %05ld).
bool IsFrameName(const std::string& name) {
  constexpr std::string_view kStart = "frame_", kEnd = ".png";
  if (name.size() < kStart.size() + 5 + kEnd.size() || !name.starts_with(kStart) ||
      !name.ends_with(kEnd))
    return false;
  return std::all_of(name.begin() + kStart.size(), name.end() - kEnd.size(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

bool IsRegular(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() == fs::file_type::regular;  // never through a link
}

// What the folder holds, split into an earlier run's files and everything else (relative paths).
struct FolderContents {
  std::vector<fs::path> run_files, foreign;
  bool frames_folder = false;  // frames/ exists and holds nothing but run files
};

FolderContents Survey(const fs::path& dir) {
  FolderContents c;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const fs::path name = e.path().filename();
    const bool is_folder = fs::symlink_status(e.path()).type() == fs::file_type::directory;
    if (is_folder && name == kFramesFolder) {
      c.frames_folder = true;
      for (const fs::directory_entry& f : fs::directory_iterator(e.path())) {
        const fs::path relative = name / f.path().filename();
        (IsRegular(f.path()) && IsRunOutput(relative) ? c.run_files : c.foreign)
            .push_back(relative);
      }
    } else {
      (IsRegular(e.path()) && IsRunOutput(name) ? c.run_files : c.foreign).push_back(name);
    }
  }
  std::sort(c.run_files.begin(), c.run_files.end());
  std::sort(c.foreign.begin(), c.foreign.end());
  return c;
}

// "'a'", "'a' and 'b'", "'a', 'b' and 3 more".
std::string Listing(const std::vector<fs::path>& paths) {
  std::string s;
  const std::size_t shown = std::min<std::size_t>(paths.size(), 2);
  for (std::size_t i = 0; i < shown; ++i)
    s += (i == 0 ? "'" : (paths.size() == 2 ? " and '" : ", '")) + paths[i].string() + "'";
  if (paths.size() > shown) s += " and " + std::to_string(paths.size() - shown) + " more";
  return s;
}

}  // namespace

bool IsRunOutput(const fs::path& relative) {
  const std::vector<fs::path> parts(relative.begin(), relative.end());
  const std::string name = relative.filename().string();
  if (parts.size() == 1)
    return IsTemporary(name) ||
           std::find(kRunFiles.begin(), kRunFiles.end(), name) != kRunFiles.end();
  return parts.size() == 2 && parts[0] == kFramesFolder && (IsFrameName(name) || IsTemporary(name));
}

void PrepareRunFolder(const fs::path& dir, bool force, const std::string& flag) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status) && !fs::is_directory(status))
    throw InputError(dir.string() + ": " + flag + ": found a file, expected a folder for the run");
  if (fs::is_directory(status)) {
    const FolderContents c = Survey(dir);
    std::vector<fs::path> all = c.run_files;
    all.insert(all.end(), c.foreign.begin(), c.foreign.end());
    std::sort(all.begin(), all.end());
    if (!all.empty() && !force)
      throw InputError(dir.string() + ": " + flag + ": the run's folder is not empty (it holds " +
                       Listing(all) +
                       "); give a new or empty folder, or --force to replace an earlier run's "
                       "outputs there");
    if (!c.foreign.empty())
      throw InputError(dir.string() + ": " + flag +
                       ": --force removes only what a superz run writes (frames/frame_NNNNN.png, "
                       "frames.csv, haptics.csv, summary.json, last_frame.png, preview.gif, "
                       "contact_sheet.png, preview.mp4), and the folder "
                       "also holds " +
                       Listing(c.foreign) + "; nothing was removed");
    for (const fs::path& relative : c.run_files) {
      if (!fs::remove(dir / relative, ec) && ec)
        throw InputError((dir / relative).string() + ": " + flag +
                         " --force: cannot remove an earlier run's file: " + ec.message());
    }
    if (c.frames_folder) fs::remove(dir / kFramesFolder, ec);  // now empty
  }
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError(dir.string() + ": " + flag +
                     ": cannot create the run's folder: " + ec.message());
  OutputFile probe(dir / "summary.json");  // can a file be made there? (removed unwritten)
}

}  // namespace superz
