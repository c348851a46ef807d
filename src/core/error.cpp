#include <tessera/core/error.hpp>

namespace tessera {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::OutOfRange: return "out of range";
    case ErrorCode::Mismatch: return "mismatch";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::Io: return "i/o error";
    case ErrorCode::Format: return "malformed file";
    case ErrorCode::LimitExceeded: return "limit exceeded";
  }
  return "unknown error";
}

}  // namespace tessera
