// libFuzzer target: the guarded Draco decoder (header guard, libdraco decode, point welding,
// polygon merge) and the mesh validation (preprocessing) every decoded upload goes through.
#include "mesh_fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  acsmesh::fuzz::quiet_openmesh();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return acsmesh::fuzz::fuzz_mesh_bytes(acsmesh::MeshFormat::kDraco, data, size);
}
