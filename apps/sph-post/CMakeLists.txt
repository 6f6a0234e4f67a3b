add_executable(sph-post main.cpp cmd_check_walls.cpp)
target_link_libraries(sph-post PRIVATE sphworks::post sphworks::io sphworks::core
                      sphworks_app_common sphworks::options)
target_sources(sph-post PRIVATE cmd_pressure_map.cpp cmd_discharge.cpp cmd_jet.cpp)
target_sources(sph-post PRIVATE cmd_plot.cpp cmd_summary.cpp)
target_sources(sph-post PRIVATE cmd_surface.cpp)
install(TARGETS sph-post RUNTIME DESTINATION bin)
