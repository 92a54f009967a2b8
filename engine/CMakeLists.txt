# acsmesh_engine: every algorithm of the pipeline; no gRPC/protobuf headers here.
# Sources are collected per area folder so that adding a file needs no edit here.
file(GLOB_RECURSE ACSMESH_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(acsmesh_engine STATIC ${ACSMESH_ENGINE_SOURCES})
target_include_directories(acsmesh_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(acsmesh_engine PUBLIC Eigen3::Eigen OpenMeshCore
                                     PRIVATE draco::draco TBB::tbb nlohmann_json::nlohmann_json
                                             Threads::Threads)
target_compile_definitions(acsmesh_engine PUBLIC _USE_MATH_DEFINES)
acsmesh_set_warnings(acsmesh_engine)
