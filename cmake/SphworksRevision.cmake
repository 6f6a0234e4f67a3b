# Script mode (cmake -P), run by the build of every target that links sphworks::core: writes
# OUT from IN with SPHWORKS_GIT_REVISION = `git describe --always --dirty` of SOURCE_DIR, and
# touches OUT only when the text changes. At configure time alone the revision went stale in an
# incremental build: binaries of a later commit reported (and fingerprinted their checkpoints
# with) the commit the build folder was configured at.
set(SPHWORKS_GIT_REVISION "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND revision)
    set(SPHWORKS_GIT_REVISION "${revision}")
  endif()
endif()
configure_file("${IN}" "${OUT}.new" @ONLY)
file(COPY_FILE "${OUT}.new" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.new")
