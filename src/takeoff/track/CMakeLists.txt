takeoff_add_library(track
  SOURCES body_outline.cc pose_space.cc pose_scorer.cc local_fit.cc cue_proposal.cc particle_filter.cc
          initialise.cc tracker.cc frame_record.cc camera_setup.cc keypoint_evidence.cc
  PUBLIC_LINK takeoff::vision takeoff::body takeoff::io)
