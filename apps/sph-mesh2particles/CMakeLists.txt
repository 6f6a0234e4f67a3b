add_executable(sph-mesh2particles main.cpp)
target_link_libraries(sph-mesh2particles PRIVATE sphworks::geometry sphworks::io sphworks::core
                      sphworks_app_common sphworks::options)
install(TARGETS sph-mesh2particles RUNTIME DESTINATION bin)
