takeoff_add_library(vision
  SOURCES background.cc evidence.cc export.cc
  PUBLIC_LINK takeoff::core takeoff::io ${OpenCV_LIBS})
# The per-pixel loops of the evidence select between values computed without
# branches; without floating-point traps (which nothing here uses) GCC may
# evaluate both sides and vectorise them.
set_source_files_properties(evidence.cc PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
