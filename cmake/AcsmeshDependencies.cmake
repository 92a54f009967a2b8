# Every dependency comes from Debian bookworm packages (scripts/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)        # no version file in Debian's package: ask without one
find_package(draco CONFIG REQUIRED)           # package name is lowercase
find_package(TBB CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
if(ACSMESH_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(ACSMESH_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
if(ACSMESH_BUILD_SERVER)
  find_package(Protobuf REQUIRED)             # module mode: Debian ships no protobuf-config.cmake
  find_package(gRPC CONFIG REQUIRED)
  find_package(spdlog CONFIG REQUIRED)
  find_package(ZLIB REQUIRED)                 # crc32() of the wire's byte streams
  find_package(OpenSSL REQUIRED)              # SHA-256 of checkpointed owners' tokens
endif()
