// The C ABI's common part: versions, the per-thread last error, status and enum names, and the
// handle table (api_internal.h).
#include <atomic>
#include <cstdio>
#include <shared_mutex>
#include <unordered_map>
#include <utility>

#include "api_internal.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/segment_event.h"

namespace labanseg::plugin {

// [SECTION] Errors

namespace {

struct LastError {
  labanseg_status status = LABANSEG_OK;
  char message[1024] = {};
};

LastError& last_error() noexcept {
  thread_local LastError error;
  return error;
}

}  // namespace

void clear_error() noexcept {
  LastError& e = last_error();
  e.status = LABANSEG_OK;
  e.message[0] = '\0';
}

labanseg_status fail(const char* function, labanseg_status status, const char* format,
                     ...) noexcept {
  LastError& e = last_error();
  e.status = status;
  const int prefix = std::snprintf(e.message, sizeof e.message, "%s: ", function);
  if (prefix > 0 && static_cast<std::size_t>(prefix) < sizeof e.message) {
    va_list args;
    va_start(args, format);
    std::vsnprintf(e.message + prefix, sizeof e.message - static_cast<std::size_t>(prefix), format,
                   args);
    va_end(args);
  }
  // One line: a message from deeper code may hold a newline.
  for (char* c = e.message; *c != '\0'; ++c) {
    if (*c == '\n' || *c == '\r') *c = ' ';
  }
  return status;
}

labanseg_status to_c_status(Status status) noexcept {
  switch (status) {
    case Status::kOk:
      return LABANSEG_OK;
    case Status::kInvalidArgument:
      return LABANSEG_ERROR_INVALID_ARGUMENT;
    case Status::kMissingRole:
      return LABANSEG_ERROR_MISSING_ROLE;
    case Status::kCorruptData:
      return LABANSEG_ERROR_CORRUPT_DATA;
    case Status::kVersionMismatch:
      return LABANSEG_ERROR_VERSION_MISMATCH;
    case Status::kBufferTooSmall:
      return LABANSEG_ERROR_BUFFER_TOO_SMALL;
    case Status::kNotReady:
      return LABANSEG_ERROR_INVALID_ARGUMENT;
    case Status::kCancelled:  // nothing the C API runs is cancellable
      return LABANSEG_ERROR_INTERNAL;
  }
  return LABANSEG_ERROR_INTERNAL;
}

// [SECTION] Handles

namespace {

constexpr int kKindShift = 56;
constexpr std::uint64_t kSerialMask = (std::uint64_t(1) << kKindShift) - 1;

struct HandleTable {
  std::shared_mutex mutex;
  std::unordered_map<std::uint64_t, std::shared_ptr<void>> objects;
  std::atomic<std::uint64_t> next_serial{1};
};

HandleTable& table() {
  static HandleTable* t = new HandleTable();  // never destroyed: handles may be freed at exit
  return *t;
}

}  // namespace

const char* handle_kind_name(HandleKind kind) noexcept {
  switch (kind) {
    case HandleKind::kModel:
      return "model";
    case HandleKind::kSkeleton:
      return "skeleton";
    case HandleKind::kStream:
      return "stream";
    case HandleKind::kSegmentation:
      return "segmentation";
  }
  return "unknown";
}

std::uint64_t add_handle(HandleKind kind, std::shared_ptr<void> object) {
  HandleTable& t = table();
  const std::uint64_t serial = t.next_serial.fetch_add(1) & kSerialMask;
  const std::uint64_t id = (static_cast<std::uint64_t>(kind) << kKindShift) | serial;
  std::unique_lock lock(t.mutex);
  t.objects.emplace(id, std::move(object));
  return id;
}

std::shared_ptr<void> find_handle(const char* function, const char* what, HandleKind kind,
                                  std::uint64_t id) noexcept {
  if (id == 0) {
    fail(function, LABANSEG_ERROR_INVALID_HANDLE, "%s is a null %s handle", what,
         handle_kind_name(kind));
    return nullptr;
  }
  const auto id_kind = static_cast<HandleKind>(id >> kKindShift);
  if (id_kind != kind) {
    fail(function, LABANSEG_ERROR_INVALID_HANDLE, "%s (0x%llx) is not a %s handle", what,
         static_cast<unsigned long long>(id), handle_kind_name(kind));
    return nullptr;
  }
  HandleTable& t = table();
  {
    std::shared_lock lock(t.mutex);
    const auto it = t.objects.find(id);
    if (it != t.objects.end()) return it->second;
  }
  fail(function, LABANSEG_ERROR_INVALID_HANDLE, "%s (0x%llx) is a freed or unknown %s handle", what,
       static_cast<unsigned long long>(id), handle_kind_name(kind));
  return nullptr;
}

labanseg_status remove_handle(const char* function, HandleKind kind, std::uint64_t id) noexcept {
  clear_error();
  if (id == 0) return LABANSEG_OK;
  std::shared_ptr<void> object = find_handle(function, "handle", kind, id);
  if (!object) return LABANSEG_ERROR_INVALID_HANDLE;
  HandleTable& t = table();
  bool removed = false;
  {
    std::unique_lock lock(t.mutex);
    removed = t.objects.erase(id) == 1;
  }
  if (!removed) {  // another thread freed it meanwhile
    return fail(function, LABANSEG_ERROR_INVALID_HANDLE, "handle (0x%llx) is a freed %s handle",
                static_cast<unsigned long long>(id), handle_kind_name(kind));
  }
  object.reset();  // the last reference (unless a call still runs): destroyed outside the lock
  return LABANSEG_OK;
}

}  // namespace labanseg::plugin

using namespace labanseg;
using namespace labanseg::plugin;

// [SECTION] C functions

extern "C" {

uint32_t labanseg_abi_version(void) {
  return LABANSEG_ABI_VERSION;
}

const char* labanseg_version_string(void) {
  return LABANSEG_PLUGIN_VERSION;
}

labanseg_status labanseg_last_error(void) {
  return last_error().status;
}

const char* labanseg_last_error_message(void) {
  return last_error().message;
}

const char* labanseg_status_name(labanseg_status status) {
  switch (status) {
    case LABANSEG_OK:
      return "ok";
    case LABANSEG_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case LABANSEG_ERROR_INVALID_HANDLE:
      return "invalid handle";
    case LABANSEG_ERROR_MISSING_ROLE:
      return "missing role";
    case LABANSEG_ERROR_CORRUPT_DATA:
      return "corrupt data";
    case LABANSEG_ERROR_VERSION_MISMATCH:
      return "version mismatch";
    case LABANSEG_ERROR_BUFFER_TOO_SMALL:
      return "buffer too small";
    case LABANSEG_ERROR_IO:
      return "cannot read";
    case LABANSEG_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case LABANSEG_ERROR_INTERNAL:
      return "internal error";
  }
  return "unknown status";
}

const char* labanseg_role_name(int32_t role) {
  if (role < 0 || role >= kRoleCount) return "";
  return labanseg::role_name(static_cast<JointRole>(role));
}

const char* labanseg_limb_name(int32_t limb) {
  if (limb == LABANSEG_LIMB_MERGED) return "both";
  if (limb < 0 || limb >= kLimbCount) return "";
  return labanseg::limb_name(static_cast<Limb>(limb));
}

const char* labanseg_event_kind_name(int32_t kind) {
  if (kind < LABANSEG_EVENT_STARTED || kind > LABANSEG_EVENT_CANCELLED) return "";
  return labanseg::segment_event_kind_name(static_cast<SegmentEventKind>(kind));
}

const char* labanseg_effort_factor_name(int32_t factor) {
  if (factor < 0 || factor >= kEffortFactorCount) return "";
  return labanseg::effort_factor_name(static_cast<EffortFactor>(factor));
}

const char* labanseg_effort_element_name(int32_t factor, int32_t element) {
  if (factor < 0 || factor >= kEffortFactorCount || element < 0 || element >= kEffortElementCount)
    return "";
  return labanseg::effort_element_name(static_cast<EffortFactor>(factor), element);
}

}  // extern "C"

// The C enums mirror the runtime's.
static_assert(LABANSEG_ROLE_COUNT == kRoleCount, "role count");
static_assert(LABANSEG_REQUIRED_ROLE_COUNT == kRequiredRoleCount, "required role count");
static_assert(LABANSEG_MAX_JOINTS_PER_ROLE == kMaxJointsPerRole, "joints per role");
static_assert(LABANSEG_ROLE_RIGHT_WRIST == static_cast<int>(JointRole::kRightWrist), "role order");
static_assert(LABANSEG_ROLE_RIGHT_ANKLE == static_cast<int>(JointRole::kRightAnkle), "role order");
static_assert(LABANSEG_LIMB_LEFT_LEG == static_cast<int>(Limb::kLeftLeg), "limb order");
static_assert(LABANSEG_EVENT_CANCELLED == static_cast<int>(SegmentEventKind::kCancelled),
              "event kinds");
static_assert(LABANSEG_EVENT_ENDED == static_cast<int>(SegmentEventKind::kEnded), "event kinds");
static_assert(LABANSEG_STREAM_BODY == static_cast<int>(SegmentStream::kBody), "event streams");
static_assert(LABANSEG_STREAM_LIMB == static_cast<int>(SegmentStream::kLimb), "event streams");
static_assert(LABANSEG_EFFORT_OUTPUT_COUNT == kEffortOutputCount, "effort outputs");
static_assert(LABANSEG_EFFORT_FACTOR_COUNT == kEffortFactorCount, "effort factors");
// No hidden padding: the layouts bindings (C#, ctypes, GDScript) write field by field.
static_assert(sizeof(labanseg_event) == 152, "labanseg_event layout");
static_assert(sizeof(labanseg_segment) == 112, "labanseg_segment layout");
static_assert(sizeof(labanseg_stream_options) == 96, "labanseg_stream_options layout");
static_assert(sizeof(labanseg_stream_stats) == 22 * 8, "labanseg_stream_stats layout");
