#pragma once

#include <Eigen/Core>
#include <string>

namespace superz {

/** How neighbouring samples are kept in one segment (DESIGN.md §4). */
enum class SegmentCriterion {
  kLinear,   // |α[i+1] − α[i]| < δ (the paper's)
  kOptical,  // |log((1 − α[i+1]) / (1 − α[i]))| < δ (the paper's Eq. 6)
};

/** Transparency semantics of re-compositing (DESIGN.md §5). */
enum class CompositeMode {
  kPaper,  // α → t·α, segments sorted by z_front (Eq. 11)
  kExact,  // τ → t·τ, overlaps tidied as OpenEXR deep images
};

/** How rasterized geometry is merged with the super-z lists (DESIGN.md §6). */
enum class MergeMethod {
  kPaper,  // the depth planes of the paper's Fig. 24: per slab, geometry around whole segments
  kExact,  // each fragment a point sample in the pixel's list, splitting the segment around it
};

struct RenderSettings {
  double step = 0.5;         // mm along the ray
  double alpha_min = 0.005;  // samples below belong to no segment
  double delta = 1.0;        // opacity threshold δ in [0, 1]
  SegmentCriterion criterion = SegmentCriterion::kLinear;
  CompositeMode mode = CompositeMode::kExact;
  MergeMethod merge = MergeMethod::kExact;           // volume-geometry merge
  Eigen::Vector3d light_direction{-0.3, 1.0, -0.5};  // direction the light travels, W
  Eigen::Vector3f background{0.0f, 0.0f, 0.0f};      // linear RGB behind everything
  double early_termination = 0.999;                  // stop compositing at this opacity
  // The cast also stores each segment's shade moment (shade_moment.h, 12 bytes a segment) so that
  // exact mode keeps the colour right after a transparency change, not only the opacity.
  bool color_moment = true;
};

std::string ToString(SegmentCriterion criterion);
std::string ToString(CompositeMode mode);
std::string ToString(MergeMethod merge);
/** "linear" | "optical"; "paper" | "exact"; "paper" | "exact". Throw InputError naming the value
 * and the choices. */
SegmentCriterion ParseSegmentCriterion(const std::string& name);
CompositeMode ParseCompositeMode(const std::string& name);
MergeMethod ParseMergeMethod(const std::string& name);

}  // namespace superz
