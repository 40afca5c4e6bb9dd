// Temporary: commands whose parts are still being built.
#include "geometry/check.h"
#include "sim/commands.h"

namespace superz {
int RecordCommand(const Args&) { throw NotCompiledError("record: not yet available"); }
int ReportCommand(const Args&) { throw NotCompiledError("report: not yet available"); }
int BenchCommand(const Args&) { throw NotCompiledError("bench: not yet available"); }
int ViewCommand(const Args&) { throw NotCompiledError("view: not yet available"); }
}  // namespace superz
