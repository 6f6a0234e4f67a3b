add_executable(sph-wall main.cpp)
target_link_libraries(sph-wall PRIVATE sphworks::geometry sphworks::io sphworks::core
                      sphworks_app_common sphworks::options)
install(TARGETS sph-wall RUNTIME DESTINATION bin)
