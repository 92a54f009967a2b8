// libFuzzer target: the binary control-space loader (deserialize_control_space), with the
// checksum fixed up and the loaded space queried and re-serialized (control_space_fuzz_support).
#include "control_space_fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > acsmesh::fuzz::fuzz_control_space_limits().max_bytes) return -1;
  const char* why = acsmesh::fuzz::run_control_space_input({data, size});
  if (*why != 0) __builtin_trap();  // a broken loader contract is a finding
  return 0;
}
