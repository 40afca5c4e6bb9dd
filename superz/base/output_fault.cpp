#include "superz/base/output_fault.h"

#include <mutex>

namespace superz {
namespace {

std::mutex& FaultMutex() {
  static std::mutex mutex;
  return mutex;
}

std::optional<OutputFault>& Fault() {
  static std::optional<OutputFault> fault;
  return fault;
}

}  // namespace

void SetOutputFaultForTesting(std::optional<OutputFault> fault) {
  const std::lock_guard lock(FaultMutex());
  Fault() = std::move(fault);
}

std::optional<OutputFault> OutputFaultFor(const std::string& file_name) {
  const std::lock_guard lock(FaultMutex());
  const std::optional<OutputFault>& fault = Fault();
  if (!fault || (!fault->file_name.empty() && fault->file_name != file_name)) return std::nullopt;
  return fault;
}

}  // namespace superz
