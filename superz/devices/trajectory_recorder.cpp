#include "superz/devices/trajectory_recorder.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "superz/base/check.h"
#include "superz/devices/trajectory_io.h"

namespace superz {

TrajectoryRecorder::TrajectoryRecorder(const std::string& path, const RecorderOptions& options)
    : path_(path), options_(options) {
  options_.block_rows = std::max<std::size_t>(1, options_.block_rows);
  buffer_.resize(options_.block_rows * kMaxCsvRowChars);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw InputError(path + ": cannot create trajectory file: " + std::strerror(errno));
  }
  const std::string header = TrajectoryCsvHeader(options_.with_buttons, options_.with_force);
  if (!WriteAll(header.data(), header.size())) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path + ": cannot write the trajectory header: " + std::strerror(errno));
  }
}

TrajectoryRecorder::~TrajectoryRecorder() { Close(); }

bool TrajectoryRecorder::WriteAll(const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      ++write_errors_;
      return false;
    }
    data += n;
    size -= std::size_t(n);
  }
  if (options_.sync) ::fsync(fd_);
  return true;
}

void TrajectoryRecorder::Record(const TrajectorySample& sample) {
  const bool finite = std::isfinite(sample.t) && sample.p_WD.allFinite() &&
                      sample.R_WD.coeffs().allFinite() && sample.R_WD.squaredNorm() > 0 &&
                      (!options_.with_force || sample.f_W.allFinite());
  if (fd_ < 0 || !finite || (has_last_time_ && !(sample.t > last_time_))) {
    ++dropped_;
    return;
  }
  TrajectorySample row = sample;
  row.R_WD.normalize();
  used_ += FormatTrajectoryCsvRow(row, options_.with_buttons, options_.with_force,
                                  buffer_.data() + used_);
  ++buffered_rows_;
  ++rows_recorded_;
  has_last_time_ = true;
  last_time_ = sample.t;
  if (buffered_rows_ == options_.block_rows) Flush();
}

bool TrajectoryRecorder::Flush() {
  if (fd_ < 0 || buffered_rows_ == 0) return fd_ >= 0;
  const bool ok = WriteAll(buffer_.data(), used_);
  if (ok) rows_written_ += buffered_rows_;
  used_ = 0;
  buffered_rows_ = 0;
  return ok;
}

void TrajectoryRecorder::Close() {
  if (fd_ < 0) return;
  Flush();
  ::close(fd_);
  fd_ = -1;
}

}  // namespace superz
