arches_add_test(transport_tests
  SOURCES Envelope_TEST.cpp Endpoints_TEST.cpp RequestSpec_TEST.cpp Producer_TEST.cpp Curve_TEST.cpp
  LIBS arches_transport)
