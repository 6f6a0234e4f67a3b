add_executable(sph-post main.cpp cmd_check_walls.cpp)
target_link_libraries(sph-post PRIVATE sphworks::post sphworks::io sphworks::core
                      sphworks_app_common sphworks::options)
install(TARGETS sph-post RUNTIME DESTINATION bin)
