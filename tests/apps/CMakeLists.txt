# End-to-end tests of the executables.
