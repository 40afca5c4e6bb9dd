// Temporary: commands whose parts are still being built.
#include "geometry/check.h"
#include "sim/commands.h"

namespace superz {}  // namespace superz
