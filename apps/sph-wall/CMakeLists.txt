add_executable(sph-wall main.cpp)
target_link_libraries(sph-wall PRIVATE sphworks::geometry sphworks::io sphworks::core
                      CLI11::CLI11 sphworks::options)
install(TARGETS sph-wall RUNTIME DESTINATION bin)
