# The acsmesh command-line tool. It only orchestrates engine stages (and, with
# ACSMESH_BUILD_SERVER, drives the service through the client library).
file(GLOB ACSMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(ACSMESH_BUILD_SERVER)
  # acsmesh_client: the C++ client library of the service (chunking, retries, deadlines).
  file(GLOB ACSMESH_CLIENT_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
  add_library(acsmesh_client STATIC ${ACSMESH_CLIENT_LIB_SOURCES})
  target_include_directories(acsmesh_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
  target_link_libraries(acsmesh_client PUBLIC acsmesh_proto PRIVATE acsmesh_health_proto
                                                                    ZLIB::ZLIB)
  acsmesh_set_warnings(acsmesh_client)
  file(GLOB ACSMESH_CLI_SERVICE_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/cli/service/*.cpp)
  list(APPEND ACSMESH_CLI_SOURCES ${ACSMESH_CLI_SERVICE_SOURCES})
endif()
add_executable(acsmesh ${ACSMESH_CLI_SOURCES})
find_package(PNG REQUIRED)  # libpng-dev: `acsmesh render` writes the docs' pictures
target_link_libraries(acsmesh PRIVATE acsmesh_engine CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                              PNG::PNG)
target_include_directories(acsmesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
if(ACSMESH_BUILD_SERVER)
  target_link_libraries(acsmesh PRIVATE acsmesh_client)
  target_compile_definitions(acsmesh PRIVATE ACSMESH_WITH_SERVICE=1)
endif()
acsmesh_set_warnings(acsmesh)
