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

# acsmesh beside CGAL's isotropic_remeshing (Debian libcgal-dev, header-only): off by default
# because CGAL is heavy to compile and only this comparison needs it.
option(ACSMESH_BUILD_CGAL_BENCH "Build bench_cgal_side_by_side (needs libcgal-dev)" OFF)
if(ACSMESH_BUILD_CGAL_BENCH)
  find_package(CGAL REQUIRED)
  add_executable(bench_cgal_side_by_side ${CMAKE_CURRENT_SOURCE_DIR}/cgal/cgal_side_by_side.cpp)
  target_link_libraries(bench_cgal_side_by_side PRIVATE acsmesh_engine CGAL::CGAL CLI11::CLI11)
endif()
