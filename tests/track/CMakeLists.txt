takeoff_add_test(track_test
  SOURCES pose_space_test.cc tracker_test.cc cue_proposal_test.cc face_facing_test.cc
  LINK takeoff::track)
