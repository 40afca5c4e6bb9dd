// Feeds a bench baseline (bench/baselines/*.json) to app/bench_replay's ReadBaseline.
#include "app/bench_replay.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  superz::fuzz::LowerInputCaps();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace superz;
  const auto path = fuzz::WriteScratchFile("baseline.json", fuzz::AsText(data, size));
  fuzz::ReadExpectingInputErrors([&] { ReadBaseline(path); });
  return 0;
}
