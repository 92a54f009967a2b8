include(GoogleTest)
# One unit-test executable for the engine; each *_test.cpp holds the tests of one concept.
file(GLOB ACSMESH_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(acsmesh_unit_tests ${ACSMESH_UNIT_TEST_SOURCES})
target_link_libraries(acsmesh_unit_tests PRIVATE acsmesh_engine GTest::gtest_main GTest::gmock
                                                 nlohmann_json::nlohmann_json)
# Unit tests may exercise internal headers (engine/src/<area>/*.hpp) such as the format readers.
target_include_directories(acsmesh_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
# fuzz_regressions_test replays fuzz/regressions/ through the fuzz targets' own support headers.
target_include_directories(acsmesh_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_compile_definitions(acsmesh_unit_tests PRIVATE
  ACSMESH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ACSMESH_SHARED_MESH_DIR="${CMAKE_SOURCE_DIR}/../shared/data/meshes"
  ACSMESH_FUZZ_REGRESSIONS_DIR="${CMAKE_SOURCE_DIR}/fuzz/regressions")
acsmesh_set_warnings(acsmesh_unit_tests)
gtest_discover_tests(acsmesh_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Integration tests run the real binaries from build/bin.
if(ACSMESH_BUILD_CLIENT)
  file(GLOB ACSMESH_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.sh)
  # service_*_test.sh start the real acsmesh-server (next to acsmesh in build/bin).
  if(NOT ACSMESH_BUILD_SERVER)
    list(FILTER ACSMESH_CLI_TESTS EXCLUDE REGEX "/service_[^/]*$")
  endif()
  foreach(script ${ACSMESH_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME integration.${name}
             COMMAND bash ${script} $<TARGET_FILE:acsmesh> ${CMAKE_CURRENT_SOURCE_DIR}/data)
    set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT 300)
  endforeach()
endif()
