#pragma once
// ServiceError: a gRPC status thrown inside a handler; the call wrapper turns it (and engine
// InputErrors) into the call's status.

#include <grpcpp/support/status.h>

#include <stdexcept>
#include <string>

#include "acsmesh/input_error.hpp"

namespace acsmesh::server {

class ServiceError : public std::runtime_error {
 public:
  ServiceError(grpc::StatusCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  grpc::StatusCode code() const { return code_; }
  grpc::Status status() const { return grpc::Status(code_, what()); }

 private:
  grpc::StatusCode code_;
};

// The status of an engine InputError per DESIGN.md §6 (limits: RESOURCE_EXHAUSTED, else
// INVALID_ARGUMENT), its message naming source, place and problem.
grpc::Status status_of(const InputError& e);

// Short upper-case name of a status code ("NOT_FOUND"), for logs.
const char* code_name(grpc::StatusCode code);

}  // namespace acsmesh::server
