# What the executables share: command-line flags and exit-code handling (header only).
add_library(sphworks_app_common INTERFACE)
target_include_directories(sphworks_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sphworks_app_common INTERFACE sphworks::core CLI11::CLI11)
