// labanseg_segment_take and labanseg_segmentation_*: a whole take segmented offline, by the
// authoring library's method registry (the same make_method("lma") as `labanseg segment`).
//
// The positions become a Take whose joints are all roots with identity rotations and the given
// positions as translations, so forward kinematics returns them exactly; a non-finite joint is
// a gap (as a marker dropout), which the body tracks treat as the loaders' gaps.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "api_internal.h"
#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/segment_band.h"

using namespace labanseg;
using namespace labanseg::plugin;

namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(' ');
  const auto last = s.find_last_not_of(' ');
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

// "name=value,name=value" (spaces around names and values ignored). Throws InputError.
MethodParams parse_params(const char* text) {
  MethodParams params;
  if (text == nullptr) return params;
  const std::string s(text);
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t end = s.find(',', pos);
    if (end == std::string::npos) end = s.size();
    const std::string item = trimmed(s.substr(pos, end - pos));
    if (!item.empty()) {
      const std::size_t eq = item.find('=');
      const std::string name = eq == std::string::npos ? "" : trimmed(item.substr(0, eq));
      if (name.empty()) throw InputError("options->params: '" + item + "' is not name=value");
      const std::string value = trimmed(item.substr(eq + 1));
      char* stop = nullptr;
      const double v = std::strtod(value.c_str(), &stop);
      if (value.empty() || stop == nullptr || *stop != '\0' || !std::isfinite(v)) {
        throw InputError("options->params: the value of " + name + " ('" + value +
                         "') is not a number");
      }
      params[name] = v;
    }
    pos = end + 1;
  }
  return params;
}

int32_t limb_from_name(const std::string& name) {
  for (int l = 0; l < kLimbCount; ++l) {
    if (name == limb_name(static_cast<Limb>(l))) return l;
  }
  return LABANSEG_LIMB_MERGED;
}

// The take the authoring methods read, from frame-major positions.
Take take_from_positions(const SkeletonObject& skeleton, const float* xyz, std::size_t frames) {
  Take take;
  take.source = "labanseg_segment_take";
  take.format = TakeFormat::kBvh;
  take.fps = skeleton.native_fps;
  take.frame_count = static_cast<int>(frames);
  const std::size_t n = skeleton.names.size();
  for (std::size_t j = 0; j < n; ++j) {
    Joint joint;
    joint.name = skeleton.names[j];
    joint.parent = -1;
    take.skeleton.joints.push_back(std::move(joint));
  }
  take.local.resize(n * frames);
  std::vector<std::uint8_t> present(n * frames, 1);
  bool any_gap = false;
  for (std::size_t i = 0; i < n * frames; ++i) {
    const float* p = xyz + 3 * i;
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) {
      take.local[i].translation = Eigen::Vector3d(p[0], p[1], p[2]);
    } else {
      present[i] = 0;
      any_gap = true;
    }
  }
  if (any_gap) take.present = std::move(present);
  validate_take(take);
  return take;
}

}  // namespace

extern "C" {

labanseg_status labanseg_segment_take(labanseg_model model, labanseg_skeleton skeleton,
                                      const float* joint_xyz, size_t float_count,
                                      size_t frame_count, const labanseg_offline_options* options,
                                      labanseg_segmentation* out) {
  static const char* const fn = "labanseg_segment_take";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    out->id = 0;
    if (options != nullptr && options->struct_size != sizeof(labanseg_offline_options)) {
      return fail(
          fn, LABANSEG_ERROR_INVALID_ARGUMENT,
          "options->struct_size is %u, expected %zu (sizeof(labanseg_offline_options), ABI %u)",
          options->struct_size, sizeof(labanseg_offline_options), LABANSEG_ABI_VERSION);
    }
    const std::string method_name =
        options != nullptr && options->method != nullptr && *options->method != '\0'
            ? options->method
            : "lma";
    const int threads = options != nullptr && options->threads != 0 ? options->threads : 1;
    if (threads < 1 || threads > 256) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "options->threads is %d, expected 1..256",
                  threads);
    }
    const auto skel =
        find_as<const SkeletonObject>(fn, "skeleton", HandleKind::kSkeleton, skeleton.id);
    if (!skel) return LABANSEG_ERROR_INVALID_HANDLE;
    const std::unique_ptr<SegmentationMethod> method = make_method(method_name);
    if (!method)
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "unknown method '%s'", method_name.c_str());
    const bool needs_model = method_name == "lma" || method_name == "lma-paper";
    std::shared_ptr<const EffortModel> effort;
    if (needs_model || model.id != 0) {
      effort = find_as<const EffortModel>(fn, "model", HandleKind::kModel, model.id);
      if (!effort) return LABANSEG_ERROR_INVALID_HANDLE;
    }

    const std::size_t joints = skel->names.size();
    if (joint_xyz == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "joint_xyz is NULL");
    const std::size_t max_frames = (std::size_t(1) << 31) / (joints * 3);
    if (frame_count == 0 || frame_count > max_frames) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "frame_count is %zu, expected 1..%zu",
                  frame_count, max_frames);
    }
    if (float_count != frame_count * joints * 3) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "joint_xyz holds %zu floats, expected %zu (%zu frames x %zu joints x 3)",
                  float_count, frame_count * joints * 3, frame_count, joints);
    }
    std::string missing;
    for (int r = 0; r < kRequiredRoleCount; ++r) {
      if (skel->roles.count[r] == 0)
        missing += (missing.empty() ? "" : ", ") + std::string(role_name(JointRole(r)));
    }
    if (!missing.empty()) {
      return fail(fn, LABANSEG_ERROR_MISSING_ROLE, "no joint is mapped to role(s) %s",
                  missing.c_str());
    }

    try {
      const MethodParams params =
          resolve_params(*method, parse_params(options ? options->params : nullptr));
      const Take take = take_from_positions(*skel, joint_xyz, frame_count);
      const BodyTracks tracks = make_body_tracks(take, skel->roles);
      if (tracks.frame_count() < kMinSegmentFrames) {
        return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                    "the take lasts %d frames at 30 Hz; segmenting needs at least %d (0.67 s)",
                    tracks.frame_count(), kMinSegmentFrames);
      }
      SegmentationInput input;
      input.take = &take;
      input.tracks = &tracks;
      input.effort_model = effort.get();
      input.threads = threads;
      const std::vector<Segment> segments = method->segment(input, params);

      auto result = std::make_shared<SegmentationObject>();
      result->segments.reserve(segments.size());
      for (const Segment& s : segments) {
        labanseg_segment c{};
        c.limb = limb_from_name(s.limb);
        c.has_effort = s.has_effort ? 1 : 0;
        c.start_frame30 = s.start_frame30;
        c.end_frame30 = s.end_frame30;
        c.start_native_frame = tracks.native_frame(s.start_frame30);
        c.end_native_frame = tracks.native_frame(s.end_frame30);
        c.start_s = tracks.time_s(s.start_frame30);
        c.end_s = tracks.time_s(s.end_frame30);
        c.confidence = s.confidence;
        for (int k = 0; k < kEffortOutputCount; ++k)
          c.effort[k] = s.effort[static_cast<std::size_t>(k)];
        result->segments.push_back(c);
      }
      out->id = add_handle(HandleKind::kSegmentation, std::move(result));
      return LABANSEG_OK;
    } catch (const InputError& e) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "%s", e.what());
    }
  });
}

labanseg_status labanseg_segmentation_count(labanseg_segmentation segmentation, size_t* out_count) {
  static const char* const fn = "labanseg_segmentation_count";
  return guarded(fn, [&]() -> labanseg_status {
    if (out_count == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out_count is NULL");
    *out_count = 0;
    const auto s = find_as<const SegmentationObject>(fn, "segmentation", HandleKind::kSegmentation,
                                                     segmentation.id);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    *out_count = s->segments.size();
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_segmentation_get(labanseg_segmentation segmentation, size_t first,
                                          size_t count, labanseg_segment* out,
                                          size_t segment_size) {
  static const char* const fn = "labanseg_segmentation_get";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr && count > 0)
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    if (segment_size != sizeof(labanseg_segment)) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "segment_size is %zu, expected %zu (sizeof(labanseg_segment), ABI %u)",
                  segment_size, sizeof(labanseg_segment), LABANSEG_ABI_VERSION);
    }
    const auto s = find_as<const SegmentationObject>(fn, "segmentation", HandleKind::kSegmentation,
                                                     segmentation.id);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    const std::size_t total = s->segments.size();
    if (first > total || count > total - first) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "segments [%zu, %zu) pass the end (%zu segments)", first, first + count, total);
    }
    for (std::size_t i = 0; i < count; ++i) out[i] = s->segments[first + i];
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_segmentation_free(labanseg_segmentation segmentation) {
  return remove_handle("labanseg_segmentation_free", HandleKind::kSegmentation, segmentation.id);
}

}  // extern "C"
