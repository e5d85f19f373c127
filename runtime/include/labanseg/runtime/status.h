// Status codes returned by every runtime call (the runtime throws no exceptions).
#pragma once

namespace labanseg {

enum class Status : int {
  kOk = 0,
  kInvalidArgument,   // a span of the wrong size, a null pointer, a value out of range
  kMissingRole,       // a joint role the method needs is not mapped to any joint
  kCorruptData,       // a model blob whose checksum or structure does not hold
  kVersionMismatch,   // a model blob written by another format version
  kBufferTooSmall,    // an output span cannot hold what must be returned
  kNotReady,          // not enough frames yet
  kCancelled,         // stopped early because the caller's cancel flag became true
};

// A short English description of a status, e.g. "invalid argument". Never null.
const char* status_message(Status status);

}  // namespace labanseg
