// libFuzzer's entry point for one harness, chosen at build time (QUADSIM_FUZZ_HARNESS).
#include "harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return quadsim::fuzz::QUADSIM_FUZZ_HARNESS(data, size);
}
