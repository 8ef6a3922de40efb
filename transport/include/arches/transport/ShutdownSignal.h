// SIGINT/SIGTERM turned into a flag that every service loop polls, so `docker stop` and Ctrl-C
// end a process cleanly (flushing what it received) instead of killing it mid-transaction.
#pragma once

namespace arches::transport {

class ShutdownSignal {
 public:
  // Installs handlers for SIGINT and SIGTERM (without SA_RESTART, so blocking calls return
  // with EINTR, which cppzmq reports as zmq::error_t). Idempotent.
  static void install();
  static bool requested();
  // Lets tests and in-process callers ask for the same shutdown.
  static void request();
  static void reset();
  static int signalNumber();  // 0 if requested without a signal
};

}  // namespace arches::transport
