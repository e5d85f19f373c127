// labanseg_stream_*: one character's live stream over the runtime's StreamSegmenter.
#include <cmath>
#include <memory>
#include <string>

#include "api_internal.h"

using namespace labanseg;
using namespace labanseg::plugin;

namespace {

labanseg_stream_options default_options() {
  const StreamOptions o;
  labanseg_stream_options c{};
  c.struct_size = sizeof(labanseg_stream_options);
  c.limbs = o.limbs;
  c.limb_streams = o.limb_streams ? 1 : 0;
  c.body_stream = o.body_stream ? 1 : 0;
  c.commit_delay_frames = o.commit_delay_frames;
  c.effort_window_frames = o.effort_window_frames;
  c.effort_after_frames = o.effort_after_frames;
  c.event_capacity = o.event_capacity;
  c.scale_frames = o.scale_frames;
  c.confidence_window = o.confidence_window;
  c.pruned_speed_threshold = o.pruned_speed_threshold;
  c.speed_sigma_s = o.speed_sigma_s;
  c.select_threshold = o.select_threshold;
  c.min_peak_speed = o.min_peak_speed;
  c.length_prior_s = o.length_prior_s;
  c.max_gap_s = o.max_gap_s;
  c.ranges_per_second = o.ranges_per_second;
  return c;
}

// The runtime's options from the C ones; the fields the C struct leaves out keep the runtime's
// defaults (StreamSegmenter::create checks the ranges).
StreamOptions to_stream_options(const labanseg_stream_options& c) {
  StreamOptions o;
  o.limbs = c.limbs;
  o.limb_streams = c.limb_streams != 0;
  o.body_stream = c.body_stream != 0;
  o.commit_delay_frames = c.commit_delay_frames;
  o.effort_window_frames = c.effort_window_frames;
  o.effort_after_frames = c.effort_after_frames;
  o.event_capacity = c.event_capacity;
  o.scale_frames = c.scale_frames;
  o.confidence_window = c.confidence_window;
  o.pruned_speed_threshold = c.pruned_speed_threshold;
  o.speed_sigma_s = c.speed_sigma_s;
  o.select_threshold = c.select_threshold;
  o.min_peak_speed = c.min_peak_speed;
  o.length_prior_s = c.length_prior_s;
  o.max_gap_s = c.max_gap_s;
  o.ranges_per_second = c.ranges_per_second;
  return o;
}

void to_c_event(const SegmentEvent& e, labanseg_event& out) {
  out.id = e.id;
  out.motion = e.motion;
  out.kind = static_cast<int32_t>(e.kind);
  out.stream = static_cast<int32_t>(e.stream);
  out.limb = static_cast<int32_t>(e.limb);
  out.label = e.label;
  out.start_s = e.start_s;
  out.end_s = e.end_s;
  out.confirmed_s = e.confirmed_s;
  out.latency_s = e.latency_s;
  out.start_frame30 = e.start_frame30;
  out.end_frame30 = e.end_frame30;
  out.start_native_frame = e.start_native_frame;
  out.end_native_frame = e.end_native_frame;
  for (int k = 0; k < kEffortOutputCount; ++k) out.effort[k] = e.effort[k];
  out.confidence = e.confidence;
  out.score = e.score;
  out.deviation = e.deviation;
  for (int f = 0; f < kEffortFactorCount; ++f) out.element[f] = e.element[f];
}

void to_c_stats(const StreamStats& s, labanseg_stream_stats& out) {
  out.frames_pushed = s.frames_pushed;
  out.frames_accepted = s.frames_accepted;
  out.frames30 = s.frames30;
  out.wrong_size_frames = s.wrong_size_frames;
  out.nonfinite_timestamps = s.nonfinite_timestamps;
  out.invalid_frames = s.invalid_frames;
  out.frames_before_first_valid = s.frames_before_first_valid;
  out.repeated_timestamps = s.repeated_timestamps;
  out.out_of_order_timestamps = s.out_of_order_timestamps;
  out.dropped_frames = s.dropped_frames;
  out.stream_restarts = s.stream_restarts;
  out.candidates_evaluated = s.candidates_evaluated;
  out.candidates_skipped = s.candidates_skipped;
  out.candidates_queued_max = s.candidates_queued_max;
  out.catch_ups = s.catch_ups;
  out.events_confirmed = s.events_confirmed;
  out.events_dropped = s.events_dropped;
  out.events_suppressed = s.events_suppressed;
  out.motions_started = s.motions_started;
  out.motions_ended = s.motions_ended;
  out.motions_cancelled = s.motions_cancelled;
  out.decoder_forgotten_frames = s.decoder_forgotten_frames;
}

std::shared_ptr<StreamObject> find_stream(const char* fn, labanseg_stream stream) noexcept {
  return find_as<StreamObject>(fn, "stream", HandleKind::kStream, stream.id);
}

}  // namespace

extern "C" {

labanseg_status labanseg_stream_options_default(labanseg_stream_options* out) {
  static const char* const fn = "labanseg_stream_options_default";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    *out = default_options();
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_stream_create(labanseg_model model, labanseg_skeleton skeleton,
                                       const labanseg_stream_options* options,
                                       labanseg_stream* out) {
  static const char* const fn = "labanseg_stream_create";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    out->id = 0;
    if (options != nullptr && options->struct_size != sizeof(labanseg_stream_options)) {
      return fail(
          fn, LABANSEG_ERROR_INVALID_ARGUMENT,
          "options->struct_size is %u, expected %zu (sizeof(labanseg_stream_options), ABI %u)",
          options->struct_size, sizeof(labanseg_stream_options), LABANSEG_ABI_VERSION);
    }
    auto m = find_as<const EffortModel>(fn, "model", HandleKind::kModel, model.id);
    if (!m) return LABANSEG_ERROR_INVALID_HANDLE;
    auto s = find_as<const SkeletonObject>(fn, "skeleton", HandleKind::kSkeleton, skeleton.id);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;

    auto stream = std::make_shared<StreamObject>();
    stream->model = std::move(m);
    stream->skeleton = std::move(s);
    StreamSkeleton desc;
    desc.joint_names = Span<const std::string_view>(stream->skeleton->name_views.data(),
                                                    stream->skeleton->name_views.size());
    desc.roles = &stream->skeleton->roles;
    desc.native_fps = stream->skeleton->native_fps;
    const StreamOptions o = to_stream_options(options != nullptr ? *options : default_options());
    std::string message;
    const Status created =
        StreamSegmenter::create(*stream->model, desc, o, stream->segmenter, &message);
    if (created != Status::kOk) return fail(fn, to_c_status(created), "%s", message.c_str());
    const Status made = stream->segmenter.make_context(stream->context);
    if (made != Status::kOk) return fail(fn, to_c_status(made), "cannot make a stream context");
    out->id = add_handle(HandleKind::kStream, std::move(stream));
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_stream_push(labanseg_stream stream, const float* joint_xyz,
                                     size_t float_count, double timestamp_s) {
  static const char* const fn = "labanseg_stream_push";
  return guarded(fn, [&]() -> labanseg_status {
    const auto s = find_stream(fn, stream);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    std::lock_guard lock(s->mutex);
    const std::size_t expected = static_cast<std::size_t>(s->segmenter.joint_count()) * 3;
    // A NULL array is pushed as an empty one, so the runtime counts it as a wrong-sized frame.
    const Span<const float> xyz(joint_xyz, joint_xyz == nullptr ? 0 : float_count);
    const Status pushed = s->segmenter.push(s->context, xyz, timestamp_s);
    if (pushed == Status::kOk) return LABANSEG_OK;
    if (joint_xyz == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "joint_xyz is NULL");
    if (float_count != expected) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "joint_xyz holds %zu floats, expected %zu (%d joints x 3)", float_count, expected,
                  s->segmenter.joint_count());
    }
    if (!std::isfinite(timestamp_s)) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "timestamp_s is %g, expected a finite time",
                  timestamp_s);
    }
    return fail(fn, to_c_status(pushed), "%s", status_message(pushed));
  });
}

labanseg_status labanseg_stream_poll(labanseg_stream stream, labanseg_event* events,
                                     size_t capacity, size_t event_size, size_t* out_count) {
  static const char* const fn = "labanseg_stream_poll";
  return guarded(fn, [&]() -> labanseg_status {
    if (out_count == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out_count is NULL");
    *out_count = 0;
    if (events == nullptr && capacity > 0)
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "events is NULL");
    if (event_size != sizeof(labanseg_event)) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "event_size is %zu, expected %zu (sizeof(labanseg_event), ABI %u)", event_size,
                  sizeof(labanseg_event), LABANSEG_ABI_VERSION);
    }
    const auto s = find_stream(fn, stream);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    std::lock_guard lock(s->mutex);
    SegmentEvent batch[16];
    std::size_t done = 0;
    while (done < capacity) {
      const std::size_t want = capacity - done < 16 ? capacity - done : 16;
      const int n = s->segmenter.poll(s->context, Span<SegmentEvent>(batch, want));
      for (int k = 0; k < n; ++k) to_c_event(batch[k], events[done + static_cast<std::size_t>(k)]);
      done += static_cast<std::size_t>(n);
      if (static_cast<std::size_t>(n) < want) break;
    }
    *out_count = done;
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_stream_finish(labanseg_stream stream) {
  static const char* const fn = "labanseg_stream_finish";
  return guarded(fn, [&]() -> labanseg_status {
    const auto s = find_stream(fn, stream);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    std::lock_guard lock(s->mutex);
    const Status st = s->segmenter.finish(s->context);
    return st == Status::kOk ? LABANSEG_OK : fail(fn, to_c_status(st), "%s", status_message(st));
  });
}

labanseg_status labanseg_stream_reset(labanseg_stream stream) {
  static const char* const fn = "labanseg_stream_reset";
  return guarded(fn, [&]() -> labanseg_status {
    const auto s = find_stream(fn, stream);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    std::lock_guard lock(s->mutex);
    s->segmenter.reset(s->context);
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_stream_stats_get(labanseg_stream stream, labanseg_stream_stats* out,
                                          size_t stats_size) {
  static const char* const fn = "labanseg_stream_stats_get";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    if (stats_size != sizeof(labanseg_stream_stats)) {
      return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT,
                  "stats_size is %zu, expected %zu (sizeof(labanseg_stream_stats), ABI %u)",
                  stats_size, sizeof(labanseg_stream_stats), LABANSEG_ABI_VERSION);
    }
    const auto s = find_stream(fn, stream);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    std::lock_guard lock(s->mutex);
    to_c_stats(s->context.stats(), *out);
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_stream_minimum_latency_s(labanseg_stream stream, double* out) {
  static const char* const fn = "labanseg_stream_minimum_latency_s";
  return guarded(fn, [&]() -> labanseg_status {
    if (out == nullptr) return fail(fn, LABANSEG_ERROR_INVALID_ARGUMENT, "out is NULL");
    const auto s = find_stream(fn, stream);
    if (!s) return LABANSEG_ERROR_INVALID_HANDLE;
    *out = s->segmenter.minimum_latency_frames() / 30.0;
    return LABANSEG_OK;
  });
}

labanseg_status labanseg_stream_free(labanseg_stream stream) {
  return remove_handle("labanseg_stream_free", HandleKind::kStream, stream.id);
}

}  // extern "C"
