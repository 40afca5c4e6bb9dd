#pragma once
// Surface models from volumes (the paper's Fig. 17e: a label replaced by a polygon surface):
// the iso-surface of a field by marching tetrahedra (each voxel cube cut into the six Kuhn
// tetrahedra along its main diagonal: no ambiguous cases, no cracks, a closed manifold for a
// field that falls below the iso-value at the grid's border), then OpenMesh quadric decimation.

#include <cstdint>
#include <functional>
#include <string_view>

#include "superz/geometry/mesh.h"
#include "superz/geometry/volume.h"

namespace superz {

struct SurfaceOptions {
  double iso = 0.5;          // iso-value of the field (a label's indicator: 1/2)
  int smoothing_passes = 1;  // binomial [1 2 1]/4 filters along x, y, z before extraction
  int target_triangles = 0;  // > 0: decimate to at most this many triangles (OpenMesh quadric)
  int downsample = 1;        // > 1: extract from the smoothed field averaged over n³ blocks
  /** Called on the calling thread as each phase ("extracting": slices of the grid,
   * "decimating": edge collapses) advances, `done` of `total`; may be empty. */
  std::function<void(std::string_view phase, double done, double total)> progress;
};

/** The surface {field = iso} in W (mm), triangles counter-clockwise seen from outside (where
 * the field is below iso). Values beyond the grid count as field.outside(). Throws InputError
 * for a non-finite iso, a negative smoothing or target, or a downsample below 1. An empty field
 * gives an empty mesh. */
Mesh ExtractSurface(const ScalarVolume& field, const SurfaceOptions& options = {});

/** The surface of one label (its indicator's 1/2 iso-surface). Throws InputError naming the
 * label and the labels present when the label has no voxel, or for an iso outside (0, 1). */
Mesh ExtractLabelSurface(const LabelVolume& volume, std::uint16_t label,
                         const SurfaceOptions& options = {});

/** Quadric-error decimation (OpenMesh) to at most target_triangles, never flipping a normal.
 * Throws InputError for a target below 4. `progress` as SurfaceOptions::progress. */
Mesh DecimateMesh(const Mesh& mesh, int target_triangles,
                  const std::function<void(std::string_view, double, double)>& progress = {});

}  // namespace superz
