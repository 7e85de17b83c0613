takeoff_add_library(biomech
  SOURCES ballistic.cc com_flight.cc contact.cc rotation.cc jump_metrics.cc phases.cc what_if.cc analysis.cc
    body_inertia.cc flight_dynamics.cc flight_depth.cc
  PUBLIC_LINK takeoff::motion takeoff::body)
