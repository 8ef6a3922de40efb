# arches_transport: ZeroMQ sockets, single-frame protobuf envelopes, stream production with
# resend, shutdown on signals, CURVE authentication. Used by the generator, the analyzer workers and the store.
add_library(arches_transport STATIC
  src/Authenticator.cpp
  src/CurveKeys.cpp
  src/Endpoints.cpp
  src/Envelope.cpp
  src/Producer.cpp
  src/Rejections.cpp
  src/RequestSpec.cpp
  src/Security.cpp
  src/ShutdownSignal.cpp
  src/Sockets.cpp)
target_include_directories(arches_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arches_transport
  PUBLIC arches_schema cppzmq CLI11::CLI11 spdlog::spdlog
  PRIVATE arches_warnings Threads::Threads)
