#pragma once
// Caps on what an input file may ask for, checked before anything is allocated for it: a header
// claiming a billion voxels, faces or samples is refused naming the file, the value and the cap,
// instead of running out of memory or time. Every cap can be raised (or lowered) through the
// environment variable named beside it; README.md "Input limits" lists the defaults.

#include <cstdint>
#include <string>

namespace superz {

struct InputLimits {
  /** SUPERZ_MAX_VOXELS: voxels of one volume (512 Mi: 1 GiB as 16-bit labels). */
  std::uint64_t max_voxels = std::uint64_t(1) << 29;
  std::uint64_t max_volume_bytes = std::uint64_t(2) << 30;  // SUPERZ_MAX_VOLUME_BYTES: its payload
  /** SUPERZ_MAX_DECOMPRESSED_BYTES: bytes inflated from one gzip stream (.inr.gz, .nii.gz). */
  std::uint64_t max_decompressed_bytes = std::uint64_t(2) << 30;
  std::uint64_t max_mesh_vertices = 50'000'000;  // SUPERZ_MAX_MESH_VERTICES
  std::uint64_t max_mesh_faces = 100'000'000;    // SUPERZ_MAX_MESH_FACES
  std::uint64_t max_face_vertices = 1024;        // SUPERZ_MAX_FACE_VERTICES: one polygon's list
  std::uint64_t max_materials = 4096;            // SUPERZ_MAX_MATERIALS: [[material]] entries
  std::uint64_t max_trajectory_samples = 100'000'000;  // SUPERZ_MAX_TRAJECTORY_SAMPLES
  /** SUPERZ_MAX_DURATION_S: seconds a trajectory, waypoint script or run may span (at 1 kHz a
   * day is 86.4 million haptic steps). */
  double max_duration_s = 86400.0;
  std::uint64_t max_nesting_depth = 64;  // SUPERZ_MAX_NESTING_DEPTH: JSON and TOML nesting
  std::uint64_t max_text_bytes = std::uint64_t(1) << 30;  // SUPERZ_MAX_TEXT_BYTES: a text file
  /** SUPERZ_ALLOW_OUTSIDE_DATA_FILES=1: an NRRD header may name a data file outside its folder. */
  bool allow_outside_data_files = false;

  /** The defaults above, each replaced by its environment variable when that is set; throws
   * InputError naming the variable, its value and what was expected for a bad one. */
  static InputLimits FromEnvironment();
};

/** InputLimits::FromEnvironment(), read once per process (a bad variable throws on every call). */
const InputLimits& DefaultInputLimits();

/** "SUPERZ_MAX_VOXELS = 1073741824": how a refusal names the cap, so the reader knows which
 * variable raises it. */
std::string CapText(const char* variable, std::uint64_t value);
std::string CapText(const char* variable, double value);

}  // namespace superz
