#pragma once
// A tmpfs mounted for one test (a small one that fills up, or a read-only one), where the test
// process may mount (root with CAP_SYS_ADMIN); otherwise why not, for the test's skip message.

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace superz::testing {

class ScratchMount {
 public:
  /** Mounts a tmpfs at `folder` (which must exist) with `options`, e.g. "size=64k" or "ro". */
  ScratchMount(const std::filesystem::path& folder, const std::string& options) : folder_(folder) {
    const bool read_only = options == "ro";
    if (::mount("superz_test", folder.c_str(), "tmpfs", read_only ? MS_RDONLY : 0,
                read_only ? "size=64k" : options.c_str()) == 0)
      mounted_ = true;
    else
      why_not_ = "cannot mount a tmpfs (" + options + ") at " + folder.string() + ": " +
                 std::strerror(errno);
  }
  ~ScratchMount() {
    if (mounted_) ::umount2(folder_.c_str(), MNT_DETACH);
  }
  ScratchMount(const ScratchMount&) = delete;
  ScratchMount& operator=(const ScratchMount&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why_not() const { return why_not_; }

 private:
  std::filesystem::path folder_;
  bool mounted_ = false;
  std::string why_not_;
};

}  // namespace superz::testing
