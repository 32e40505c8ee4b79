// libFuzzer entry point of one target; ADAM_FUZZ_TARGET names its function (fuzz/CMakeLists.txt).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return adam::fuzz::ADAM_FUZZ_TARGET(data, size);
}
