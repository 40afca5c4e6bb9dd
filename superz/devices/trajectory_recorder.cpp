#include "superz/devices/trajectory_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "superz/base/check.h"
#include "superz/devices/trajectory_io.h"

namespace superz {

TrajectoryRecorder::TrajectoryRecorder(const std::string& path, const RecorderOptions& options)
    : path_(path), options_(options), file_(path, 0) {
  options_.block_rows = std::max<std::size_t>(1, options_.block_rows);
  buffer_.resize(options_.block_rows * kMaxCsvRowChars);
  const std::string header = TrajectoryCsvHeader(options_.with_buttons, options_.with_force);
  if (!WriteAll(header.data(), header.size())) throw InputError(error_);
}

TrajectoryRecorder::~TrajectoryRecorder() { Close(); }

void TrajectoryRecorder::Failed(const std::string& message) {
  ++write_errors_;
  if (error_.empty()) error_ = message;
  file_.Discard();
}

bool TrajectoryRecorder::WriteAll(const char* data, std::size_t size) {
  try {
    file_.Write(std::string_view(data, size));  // unbuffered: one write(2) loop
    if (options_.sync) file_.Sync();
    return true;
  } catch (const InputError& e) {
    Failed(e.what());
    return false;
  }
}

void TrajectoryRecorder::Record(const TrajectorySample& sample) {
  const bool finite = std::isfinite(sample.t) && sample.p_WD.allFinite() &&
                      sample.R_WD.coeffs().allFinite() && sample.R_WD.squaredNorm() > 0 &&
                      (!options_.with_force || sample.f_W.allFinite());
  if (!file_.is_open() || !finite || (has_last_time_ && !(sample.t > last_time_))) {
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
  if (!file_.is_open() || buffered_rows_ == 0) return file_.is_open();
  const bool ok = WriteAll(buffer_.data(), used_);
  if (ok) rows_written_ += buffered_rows_;
  used_ = 0;
  buffered_rows_ = 0;
  return ok;
}

bool TrajectoryRecorder::Close() {
  if (!file_.is_open()) return committed_;
  if (!Flush()) return false;
  try {
    file_.Commit();
  } catch (const InputError& e) {
    Failed(e.what());
    return false;
  }
  committed_ = true;
  return true;
}

}  // namespace superz
