# acsmesh-server: the gRPC service. It only orchestrates engine stages (no algorithms here).
# The service code is a static library so that the fuzz target can call the handlers in-process;
# main.cpp (flags, listening, signals) is the executable.
file(GLOB ACSMESH_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM ACSMESH_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(acsmesh_server_lib STATIC ${ACSMESH_SERVER_SOURCES})
target_include_directories(acsmesh_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(acsmesh_server_lib PUBLIC acsmesh_engine acsmesh_proto gRPC::grpc++
                                                spdlog::spdlog fmt::fmt
                                         PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB
                                                 OpenSSL::Crypto Threads::Threads)
acsmesh_set_warnings(acsmesh_server_lib)

add_executable(acsmesh-server ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(acsmesh-server PRIVATE acsmesh_server_lib gRPC::grpc++_reflection
                                             CLI11::CLI11 Threads::Threads)
acsmesh_set_warnings(acsmesh-server)
