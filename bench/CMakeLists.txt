# acsmesh_bench: every bench/*.cpp in one Google Benchmark executable (-DACSMESH_BUILD_BENCH=ON).
file(GLOB ACSMESH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(acsmesh_bench ${ACSMESH_BENCH_SOURCES})
target_link_libraries(acsmesh_bench PRIVATE acsmesh_engine benchmark::benchmark
                                            benchmark::benchmark_main)
acsmesh_set_warnings(acsmesh_bench)
