# libFuzzer targets (ACSMESH_BUILD_FUZZERS=ON, clang; scripts/fuzz.sh builds and runs them).
# The engine and server code they link is instrumented by cmake/AcsmeshSanitizers.cmake.
function(acsmesh_fuzzer name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  acsmesh_set_warnings(${name})
endfunction()

acsmesh_fuzzer(draco_decode_fuzzer acsmesh_engine)
acsmesh_fuzzer(obj_reader_fuzzer acsmesh_engine)
acsmesh_fuzzer(off_reader_fuzzer acsmesh_engine)
acsmesh_fuzzer(ply_reader_fuzzer acsmesh_engine)
acsmesh_fuzzer(stl_reader_fuzzer acsmesh_engine)
acsmesh_fuzzer(control_space_loader_fuzzer acsmesh_engine)

set(ACSMESH_FUZZERS draco_decode_fuzzer obj_reader_fuzzer off_reader_fuzzer ply_reader_fuzzer
                    stl_reader_fuzzer control_space_loader_fuzzer)
if(ACSMESH_BUILD_SERVER)
  acsmesh_fuzzer(service_requests_fuzzer acsmesh_server_lib ZLIB::ZLIB)
  list(APPEND ACSMESH_FUZZERS service_requests_fuzzer)
  # Seed generator: a plain program (no libFuzzer main) using the project's writers.
  add_executable(acsmesh_fuzz_seeds ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cpp)
  target_link_libraries(acsmesh_fuzz_seeds PRIVATE acsmesh_engine acsmesh_proto)
  acsmesh_set_warnings(acsmesh_fuzz_seeds)
endif()
add_custom_target(acsmesh_fuzzers DEPENDS ${ACSMESH_FUZZERS})
