#include "app/output_paths.h"

#include <cctype>
#include <system_error>

#include "superz/base/check.h"
#include "superz/base/output_file.h"

namespace superz {

void CheckWritableFile(const std::filesystem::path& file, const std::string& flag) {
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : ".";
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string() + ": " + flag + ": found a folder, expected a file name");
  if (!std::filesystem::is_directory(folder, ec))
    throw InputError(file.string() + ": " + flag + ": the folder '" + folder.string() +
                     "' does not exist, expected an existing folder");
  // A file can be made there (the folder is writable, the name is not a device): made and
  // removed at once, unwritten.
  try {
    OutputFile probe(file, 0);
  } catch (const InputError& e) {
    throw InputError(flag + ": " + e.what());
  }
}

void CheckImageFile(const std::filesystem::path& file, const std::string& flag) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".pfm" && ext != ".exr")
    throw InputError(file.string() + ": " + flag + ": unknown image extension \"" + ext +
                     "\", expected .png, .pfm or .exr");
  CheckWritableFile(file, flag);
}

}  // namespace superz
