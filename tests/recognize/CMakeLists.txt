takeoff_add_test(recognize_test
  SOURCES hmm_test.cc gmm_test.cc
  LINK takeoff::recognize)
