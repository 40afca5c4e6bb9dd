#include "superz/render/render_settings.h"

#include "superz/base/check.h"

namespace superz {

std::string ToString(SegmentCriterion criterion) {
  return criterion == SegmentCriterion::kLinear ? "linear" : "optical";
}

std::string ToString(CompositeMode mode) {
  return mode == CompositeMode::kPaper ? "paper" : "exact";
}

std::string ToString(MergeMethod merge) { return merge == MergeMethod::kPaper ? "paper" : "exact"; }

SegmentCriterion ParseSegmentCriterion(const std::string& name) {
  if (name == "linear") return SegmentCriterion::kLinear;
  if (name == "optical") return SegmentCriterion::kOptical;
  throw InputError("criterion: got \"" + name + "\", expected \"linear\" or \"optical\"");
}

CompositeMode ParseCompositeMode(const std::string& name) {
  if (name == "paper") return CompositeMode::kPaper;
  if (name == "exact") return CompositeMode::kExact;
  throw InputError("mode: got \"" + name + "\", expected \"paper\" or \"exact\"");
}

MergeMethod ParseMergeMethod(const std::string& name) {
  if (name == "paper") return MergeMethod::kPaper;
  if (name == "exact") return MergeMethod::kExact;
  throw InputError("merge: got \"" + name + "\", expected \"paper\" or \"exact\"");
}

}  // namespace superz
