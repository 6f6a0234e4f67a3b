# Generators of the shipped inputs (run by hand; their outputs are committed): not installed.
add_executable(make-valley-dem make_valley_dem.cpp)
target_link_libraries(make-valley-dem PRIVATE GDAL::GDAL)
