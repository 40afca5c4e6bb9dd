#pragma once
// `--set material.NAME.KEY=VALUE` on the materials LoadScene makes from the volume when a scene
// lists none (a .seg.nrrd's segments, a phantom's materials, labelN): the same keys, checks and
// messages as on a scene's [[material]] entries.

#include <string>
#include <vector>

#include "superz/sim/scene.h"

namespace superz {

/** Applies `overrides` (SceneDescription::material_overrides) to `materials` by name: their
 * look and haptics keys (color, opacity, transparency, shading, haptics). Throws InputError for
 * a name none has (listing theirs), a bad value or another key, naming `file` and the key. */
void ApplyMaterialOverrides(const std::vector<std::string>& overrides, const std::string& file,
                            std::vector<SceneMaterial>& materials);

}  // namespace superz
