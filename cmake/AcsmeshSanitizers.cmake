# ACSMESH_SANITIZE=ON instruments everything we compile with ASan + UBSan; UB aborts the test.
if(ACSMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ACSMESH_BUILD_FUZZERS=ON: everything we compile gets libFuzzer coverage hooks plus ASan + UBSan
# (UB aborts, so the fuzzer reports it); only the fuzz targets link libFuzzer's main.
if(ACSMESH_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ACSMESH_BUILD_FUZZERS needs clang (CXX=clang++-14), not "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
