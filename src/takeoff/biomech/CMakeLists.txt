takeoff_add_library(biomech
  SOURCES ballistic.cc contact.cc rotation.cc jump_metrics.cc phases.cc what_if.cc analysis.cc
  PUBLIC_LINK takeoff::motion)
