# Label `paraview` (not in the default suite: it installs Debian's paraview on first use and
# fetches its Python modules, scripts/paraview-python.sh): every output of a short run opened with
# ParaView's own readers, the solver's XDMF as a time series, and their values checked.
#     ctest --test-dir build -L paraview --output-on-failure
add_test(NAME paraview_outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_outputs.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(paraview_outputs PROPERTIES LABELS paraview TIMEOUT 900)
