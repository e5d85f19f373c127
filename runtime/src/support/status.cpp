#include "labanseg/runtime/status.h"

namespace labanseg {

const char* status_message(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kMissingRole: return "a required joint role is not mapped";
    case Status::kCorruptData: return "corrupt data";
    case Status::kVersionMismatch: return "version mismatch";
    case Status::kBufferTooSmall: return "buffer too small";
    case Status::kNotReady: return "not enough frames yet";
    case Status::kCancelled: return "cancelled";
  }
  return "unknown status";
}

}  // namespace labanseg
