configure_file(version.h.in ${PROJECT_BINARY_DIR}/src/takeoff/core/version.h @ONLY)
takeoff_add_library(core
  SOURCES error.cc progress.cc parallel_for.cc
  PUBLIC_LINK Threads::Threads)
