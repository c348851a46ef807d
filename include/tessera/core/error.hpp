// Errors: every misuse of the API and every bad input is reported by throwing
// tessera::Error, whose message names what was wrong (the field, the value and
// the limit). Nothing is drawn or written when a call throws.
#pragma once

#include <stdexcept>
#include <string>

namespace tessera {

enum class ErrorCode {
  InvalidArgument,  // a value out of its documented range (enum, size, index)
  OutOfRange,       // an index or offset past the end of a buffer
  Mismatch,         // objects that must agree do not (target sizes, formats)
  Unsupported,      // valid input that this implementation does not handle
  Io,               // a file could not be read or written
  Format,           // a file's contents are malformed
  LimitExceeded,    // a size above the implementation's limits
};

const char* toString(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace tessera
