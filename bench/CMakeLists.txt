# Benchmarks: Google Benchmark micro-benchmarks (bench/*.cpp, one executable) and end-to-end
# programs (bench/e2e/*.cpp, one executable each) that time whole stages on real meshes.
file(GLOB ACSMESH_MICRO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(ACSMESH_MICRO_BENCH_SOURCES)
  add_executable(acsmesh_bench ${ACSMESH_MICRO_BENCH_SOURCES})
  target_link_libraries(acsmesh_bench PRIVATE acsmesh_engine benchmark::benchmark_main)
  acsmesh_set_warnings(acsmesh_bench)
endif()

file(GLOB ACSMESH_E2E_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cpp)
foreach(src ${ACSMESH_E2E_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE acsmesh_engine TBB::tbb CLI11::CLI11)
  acsmesh_set_warnings(bench_${name})
endforeach()
