// libFuzzer target: the windIO blade reader must accept or raise InputError,
// never crash, hang or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "problems/blade/windio.h"
#include "problems/types.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bladepath::ParseWindioBlade(text, "fuzz");
  } catch (const bladepath::InputError&) {
  }
  return 0;
}
