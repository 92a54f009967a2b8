# The acsmesh command-line tool. It only orchestrates engine stages.
file(GLOB ACSMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(acsmesh ${ACSMESH_CLI_SOURCES})
find_package(PNG REQUIRED)  # libpng-dev: `acsmesh render` writes the docs' pictures
target_link_libraries(acsmesh PRIVATE acsmesh_engine CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                              PNG::PNG)
acsmesh_set_warnings(acsmesh)
