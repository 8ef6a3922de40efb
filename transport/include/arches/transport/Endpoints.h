// Default endpoints of the pipeline (all loopback) and the checks applied before binding.
#pragma once

#include <string>

namespace arches::transport {

// Where each stable part binds unless told otherwise. Workers connect to these.
inline constexpr const char* kDefaultWorkEndpoint = "tcp://127.0.0.1:5555";     // generator PUSH
inline constexpr const char* kDefaultResultEndpoint = "tcp://127.0.0.1:5556";   // store PULL
inline constexpr const char* kDefaultControlEndpoint = "tcp://127.0.0.1:5557";  // store ROUTER
inline constexpr const char* kDefaultReplayEndpoint = "tcp://127.0.0.1:5558";   // replay PUSH

// True for ipc://, inproc:// and tcp:// addresses on 127.0.0.0/8, ::1 or "localhost".
bool isLoopback(const std::string& endpoint);

// Throws std::invalid_argument naming the endpoint if it is not of the form
// transport://address accepted by ZeroMQ (tcp, ipc, inproc).
void checkEndpointSyntax(const std::string& endpoint);

}  // namespace arches::transport
