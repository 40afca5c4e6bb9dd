#include "superz/devices/unit_rotation.h"

#include <cmath>

#include "superz/base/check.h"
#include "superz/base/source_location.h"
#include "superz/base/text_fields.h"

namespace superz {

void CheckUnitNorm(double norm, const std::string& what, const std::string& name, int line,
                   int column, double silent, double normalise,
                   std::vector<std::string>* warnings) {
  const double e = std::abs(norm - 1);
  if (e <= silent) return;
  if (e <= normalise) {
    warnings->push_back(
        FileLocation(name, line, column) + what + " has norm " + FormatNumber9(norm) +
        ", not 1; normalised (|norm - 1| <= " + FormatNumber9(normalise) + " is normalised)");
    return;
  }
  throw InputError(FileLocation(name, line, column) + what + " has norm " + FormatNumber9(norm) +
                   ", expected 1 (|norm - 1| <= " + FormatNumber9(normalise) +
                   " is normalised with a warning, more is rejected)");
}

}  // namespace superz
