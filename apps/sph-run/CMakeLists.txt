add_executable(sph-run main.cpp)
target_link_libraries(sph-run PRIVATE sphworks::pipeline sphworks::io sphworks::core
                      sphworks_app_common sphworks::options)
# The MPI launcher found at configure time, the default of --mpiexec.
target_compile_definitions(sph-run PRIVATE SPHWORKS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
install(TARGETS sph-run RUNTIME DESTINATION bin)
