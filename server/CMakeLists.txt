# acsmesh-server: the gRPC service. It only orchestrates engine stages (no algorithms here).
file(GLOB ACSMESH_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(acsmesh-server ${ACSMESH_SERVER_SOURCES})
target_link_libraries(acsmesh-server PRIVATE acsmesh_engine acsmesh_proto gRPC::grpc++_reflection
                                             gRPC::grpc++ spdlog::spdlog CLI11::CLI11
                                             nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB OpenSSL::Crypto
                                             Threads::Threads)
acsmesh_set_warnings(acsmesh-server)
