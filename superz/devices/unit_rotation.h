#pragma once
// Rotations read from text (trajectory quaternions and axes, waypoint quaternions) must be unit
// within a tolerance; this is the one check and its messages.

#include <string>
#include <vector>

namespace superz {

/** With e = |norm − 1|: e <= silent is accepted, e <= normalise is accepted with a warning
 * "file:line:column: WHAT has norm N, not 1; normalised ..." appended to *warnings, larger throws
 * InputError at that place. */
void CheckUnitNorm(double norm, const std::string& what, const std::string& name, int line,
                   int column, double silent, double normalise, std::vector<std::string>* warnings);

}  // namespace superz
