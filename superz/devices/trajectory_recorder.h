#pragma once
// Records device samples to the trajectory CSV format (devices/trajectory_io.h), block by block,
// so that a killed process loses at most the last block. The rows go to a temporary name beside
// the final one (base/output_file.h) and Close() renames it: a file under the final name is a
// whole recording; after a kill, the temporary holds every block but the last.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "superz/base/output_file.h"
#include "superz/devices/trajectory.h"

namespace superz {

struct RecorderOptions {
  std::size_t block_rows = 250;  // rows per write; a killed process loses at most these
  bool with_buttons = false;     // write the buttons column
  bool with_force = false;       // write fx,fy,fz
  bool sync = false;             // fsync each block (also survives a power cut; slower)
};

/** Writes the header at once, then whole blocks of rows, each with a single write(2) of complete
 * lines: at every moment the temporary file is valid CSV ending in a complete row. Record never
 * throws and allocates nothing (the block buffer is sized up front); samples with a non-finite
 * value or a time not after the previous one are dropped and counted, so the file always reads
 * back. A write error (a full disk) removes the temporary, is counted and kept in error(), and
 * later rows are dropped: no partial recording ever takes the final name. */
class TrajectoryRecorder {
 public:
  /** Creates the temporary beside path and writes the header; throws InputError naming path
   * and the reason when it cannot. */
  TrajectoryRecorder(const std::string& path, const RecorderOptions& options = {});
  ~TrajectoryRecorder();
  TrajectoryRecorder(const TrajectoryRecorder&) = delete;
  TrajectoryRecorder& operator=(const TrajectoryRecorder&) = delete;

  void Record(const TrajectorySample& sample);
  /** Writes the rows still buffered (a partial block). Returns false on a write error. */
  bool Flush();
  /** Flushes, fsyncs, closes and renames onto path; later records are dropped. Returns whether
   * the whole recording is now under path (false after a write error: see error()). */
  bool Close();

  const std::string& path() const { return path_; }
  /** Where the rows are until Close(): the temporary name; empty once closed or failed. */
  const std::filesystem::path& writing_path() const { return file_.temp_path(); }
  /** The first write error's message (path and reason); empty when there was none. */
  const std::string& error() const { return error_; }
  std::uint64_t rows_recorded() const { return rows_recorded_; }  // accepted rows
  std::uint64_t rows_written() const { return rows_written_; }    // rows in the file
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t write_errors() const { return write_errors_; }

 private:
  bool WriteAll(const char* data, std::size_t size);
  void Failed(const std::string& message);

  std::string path_;
  RecorderOptions options_;
  OutputFile file_;
  std::string error_;
  bool committed_ = false;
  std::vector<char> buffer_;  // block_rows · kMaxCsvRowChars bytes
  std::size_t used_ = 0;      // bytes of buffer_ holding rows
  std::size_t buffered_rows_ = 0;
  bool has_last_time_ = false;
  double last_time_ = 0;
  std::uint64_t rows_recorded_ = 0;
  std::uint64_t rows_written_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t write_errors_ = 0;
};

}  // namespace superz
