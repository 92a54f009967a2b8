// libFuzzer target: the PLY reader (read_mesh_bytes with MeshFormat::kPly) and preprocessing.
#include "mesh_fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  acsmesh::fuzz::quiet_openmesh();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return acsmesh::fuzz::fuzz_mesh_bytes(acsmesh::MeshFormat::kPly, data, size);
}
