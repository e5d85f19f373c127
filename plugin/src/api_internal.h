// What the C ABI's implementation files share (private to liblabanseg): the per-thread last
// error, the boundary guard that turns every C++ exception into a status, the handle table,
// and the objects behind the handles.
#pragma once

#include <cstdarg>
#include <cstdint>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "labanseg/labanseg.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/joint_roles.h"
#include "labanseg/runtime/status.h"
#include "labanseg/runtime/stream_segmenter.h"

namespace labanseg::plugin {

// [SECTION] Errors

// Clears this thread's last error (every status-returning call starts with it).
void clear_error() noexcept;
// Sets this thread's last error to `status` and "function: <printf message>" (a fixed buffer:
// no allocation) and returns `status`.
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
labanseg_status
fail(const char* function, labanseg_status status, const char* format, ...) noexcept;

// The C status for a runtime Status.
labanseg_status to_c_status(Status status) noexcept;

// Runs `body` (returning labanseg_status) with the last error cleared; any exception becomes
// OUT_OF_MEMORY or INTERNAL with its message. Nothing escapes.
template <typename Body>
labanseg_status guarded(const char* function, Body&& body) noexcept {
  try {
    clear_error();
    return body();
  } catch (const std::bad_alloc&) {
    return fail(function, LABANSEG_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return fail(function, LABANSEG_ERROR_INTERNAL, "%s", e.what());
  } catch (...) {
    return fail(function, LABANSEG_ERROR_INTERNAL, "unknown exception");
  }
}

// [SECTION] Handles
//
// An id is (kind << 56) | serial; serials come from one counter and are never reused, so a
// freed handle stays invalid. The table owns one reference to each live object; lookups hand
// out more (a stream pushed on one thread while another frees it finishes its push).

enum class HandleKind : std::uint64_t { kModel = 1, kSkeleton = 2, kStream = 3, kSegmentation = 4 };

const char* handle_kind_name(HandleKind kind) noexcept;
// Registers `object` and returns its new id. Throws std::bad_alloc.
std::uint64_t add_handle(HandleKind kind, std::shared_ptr<void> object);
// The object of `id` when it is a live handle of `kind`; else null, with the last error set to
// INVALID_HANDLE saying which of null / other kind / freed it is (`what` names the argument).
std::shared_ptr<void> find_handle(const char* function, const char* what, HandleKind kind,
                                  std::uint64_t id) noexcept;
// Drops the table's reference. OK for id 0 (a no-op); INVALID_HANDLE for anything not live.
labanseg_status remove_handle(const char* function, HandleKind kind, std::uint64_t id) noexcept;

template <typename T>
std::shared_ptr<T> find_as(const char* function, const char* what, HandleKind kind,
                           std::uint64_t id) noexcept {
  return std::static_pointer_cast<T>(find_handle(function, what, kind, id));
}

// [SECTION] Objects

struct SkeletonObject {
  std::vector<std::string> names;
  std::vector<std::string_view> name_views;  // into `names`
  std::vector<std::int32_t> parents;         // -1 for roots (all -1 when none were given)
  double native_fps = 0.0;
  RoleMap roles;  // explicit roles, then detected ones
};

struct StreamObject {
  std::shared_ptr<const EffortModel> model;  // kept alive for the segmenter
  std::shared_ptr<const SkeletonObject> skeleton;
  StreamSegmenter segmenter;
  StreamContext context;
  std::mutex mutex;  // one call at a time on a stream
};

struct SegmentationObject {
  std::vector<labanseg_segment> segments;
};

}  // namespace labanseg::plugin
