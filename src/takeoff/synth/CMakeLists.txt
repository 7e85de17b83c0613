takeoff_add_library(synth
  SOURCES raster.cc skill_motion.cc body_mesh.cc renderer.cc clip_motion.cc captured_motion.cc bvh_motion.cc clip.cc
  PUBLIC_LINK takeoff::io takeoff::body takeoff::track ${OpenCV_LIBS})
