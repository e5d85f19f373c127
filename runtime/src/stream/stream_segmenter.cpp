// The stream segmenter's definition, contexts and input path (stream_segmenter.h): frame
// checks, timestamps, resampling, body frame; the limbs' pipeline is stream_limb.cpp.
//
// [SECTION] Definition
// [SECTION] Contexts
// [SECTION] Input frames and timestamps
// [SECTION] Events
#include "labanseg/runtime/stream_segmenter.h"

#include <algorithm>
#include <cmath>

#include "labanseg/runtime/segment_band.h"
#include "labanseg/runtime/shift_ensemble.h"
#include "stream_state.h"

namespace labanseg {

using namespace stream_detail;

namespace {

// A coordinate beyond this (in the caller's unit) marks a joint as bad, like a NaN.
constexpr float kMaxCoordinate = 1e6f;

Status fail(Status status, std::string* message, const std::string& text) {
  if (message != nullptr) *message = "stream segmenter: " + text;
  return status;
}

// [SECTION] Definition

Status check_options(const StreamOptions& o, std::string* message) {
  auto bad = [&](const char* what) { return fail(Status::kInvalidArgument, message, what); };
  if (!(o.boundaries.sigma_frames >= 0.f && o.boundaries.sigma_frames <= 15.f))
    return bad("boundaries.sigma_frames must be in [0, 15] frames");
  if (!std::isfinite(o.boundaries.rise_threshold)) return bad("boundaries.rise_threshold must be finite");
  if (!(o.pruned_speed_threshold > 0.0) || !std::isfinite(o.pruned_speed_threshold))
    return bad("pruned_speed_threshold must be > 0 body units/s");
  if (!(o.speed_sigma_s >= 0.0 && o.speed_sigma_s <= 0.5)) return bad("speed_sigma_s must be in [0, 0.5] s");
  if (o.limbs != 2 && o.limbs != 4) return bad("limbs must be 2 (arms) or 4 (arms and legs)");
  if (o.scale_frames < 1 || o.scale_frames > 3000) return bad("scale_frames must be in [1, 3000]");
  if (!(o.max_gap_s > 0.0 && o.max_gap_s <= 10.0)) return bad("max_gap_s must be in (0, 10] s");
  if (o.event_capacity < 1 || o.event_capacity > 65536) return bad("event_capacity must be in [1, 65536]");
  if (o.confidence_window < 1 || o.confidence_window > (1 << 20))
    return bad("confidence_window must be in [1, 1048576]");
  if (o.running_warmup_candidates < 1) return bad("running_warmup_candidates must be >= 1");
  if (o.end_patience_frames < -1 || o.end_patience_frames > 300) return bad("end_patience_frames must be in [-1, 300]");
  return Status::kOk;
}

// The gather of one role's position: the mean of its joints (authoring's role_pose_at()).
bool role_position(const StreamDefinition& def, Span<const float> xyz, int role, Vec3f& out) {
  const int n = def.roles.count[role];
  double sum[3] = {0.0, 0.0, 0.0};
  bool ok = true;
  for (int k = 0; k < n; ++k) {
    const std::size_t j = static_cast<std::size_t>(def.roles.joint[role][k]) * 3;
    for (int a = 0; a < 3; ++a) {
      const float c = xyz[j + static_cast<std::size_t>(a)];
      ok = ok && std::isfinite(c) && std::fabs(c) <= kMaxCoordinate;
      sum[a] += c;
    }
  }
  out = Vec3f{static_cast<float>(sum[0] / n), static_cast<float>(sum[1] / n), static_cast<float>(sum[2] / n)};
  return ok;
}

}  // namespace

StreamSegmenter::StreamSegmenter() = default;
StreamSegmenter::~StreamSegmenter() = default;
StreamSegmenter::StreamSegmenter(StreamSegmenter&&) noexcept = default;
StreamSegmenter& StreamSegmenter::operator=(StreamSegmenter&&) noexcept = default;

Status StreamSegmenter::create(const EffortModel& model, const StreamSkeleton& skeleton,
                               const StreamOptions& options, StreamSegmenter& out, std::string* message) {
  out.definition_.reset();
  if (model.empty()) return fail(Status::kInvalidArgument, message, "the Effort model is empty");
  std::string bank_message;
  const Status bank = model.check_feature_bank(&bank_message);
  if (bank != Status::kOk) return fail(bank, message, bank_message);
  if (skeleton.joint_names.empty()) return fail(Status::kInvalidArgument, message, "the skeleton has no joints");
  if (!(skeleton.native_fps > 0.0 && skeleton.native_fps <= 2000.0)) {
    return fail(Status::kInvalidArgument, message, "native_fps must be in (0, 2000] Hz");
  }
  const Status checked = check_options(options, message);
  if (checked != Status::kOk) return checked;

  auto def = std::make_unique<StreamDefinition>();
  def->model = &model;
  def->options = options;
  def->joint_count = static_cast<int>(skeleton.joint_names.size());
  def->native_fps = skeleton.native_fps;
  if (skeleton.roles != nullptr) def->roles = *skeleton.roles;
  detect_roles(skeleton.joint_names, def->roles);
  std::string missing;
  const int needed = options.limbs == 4 ? kRoleCount : kRequiredRoleCount;
  for (int r = 0; r < needed; ++r) {
    if (def->roles.count[r] == 0) missing += std::string(missing.empty() ? "" : ", ") + role_name(static_cast<JointRole>(r));
  }
  if (!missing.empty()) {
    return fail(Status::kMissingRole, message, "no joint found for role(s) " + missing +
                                                   " (pass StreamSkeleton::roles to map them)");
  }
  for (int r = 0; r < kRoleCount; ++r) {
    for (int k = 0; k < def->roles.count[r]; ++k) {
      const int j = def->roles.joint[r][k];
      if (j < 0 || j >= def->joint_count) {
        return fail(Status::kInvalidArgument, message,
                    std::string("role ") + role_name(static_cast<JointRole>(r)) + " maps to joint " +
                        std::to_string(j) + ", outside the skeleton's " + std::to_string(def->joint_count) + " joints");
      }
    }
  }
  def->legs_mapped = def->roles.has_legs();
  def->limb_count = options.limbs;
  for (int i = 0; i < def->limb_count; ++i) def->limbs[i] = static_cast<Limb>(i);

  def->max_shift = model.max_shift();
  def->shift_count = model.shift_count();
  def->input_count = model.input_count();
  def->features.assign(model.input_features().begin(), model.input_features().end());
  def->evaluate_all_features = def->input_count * 12 > FeatureBank::feature_count();
  def->row_index.resize(static_cast<std::size_t>(def->shift_count));
  for (int k = 0; k < def->shift_count; ++k) def->row_index[static_cast<std::size_t>(k)] = k;
  def->running_standardizer =
      options.standardization == StreamStandardization::kRunning ||
      (options.standardization == StreamStandardization::kModelDefault &&
       model.standardization() == EffortStandardization::kPerGroup);

  // Speed smoothing as limb_signals.h's distal_speed(frames, fps, sigma_s) does it (smoothing.h).
  const double speed_sigma = options.speed_sigma_s * kClassifierFps;
  def->speed_radius = gaussian_radius(speed_sigma);
  def->speed_kernel.resize(static_cast<std::size_t>(2 * def->speed_radius + 1));
  gaussian_kernel<double>(speed_sigma, Span<double>(def->speed_kernel));
  def->score_radius = gaussian_radius(options.boundaries.sigma_frames);
  def->score_kernel.resize(static_cast<std::size_t>(2 * def->score_radius + 1));
  gaussian_kernel<float>(options.boundaries.sigma_frames, Span<float>(def->score_kernel));
  def->feature_lag = def->max_shift + 2;

  // Capacities. A frame's boundary status is decided speed_lag frames after it; the feature
  // window of an end reaches 100 frames back plus the lag; minima of the speed are >= 2 frames
  // apart, so 100 frames hold at most 51 boundaries.
  const int speed_lag = def->speed_radius + 2;
  const int lag = std::max(speed_lag, def->feature_lag);
  def->window_frames = kMaxSegmentFrames + 2 * def->feature_lag;
  def->frame_capacity = def->window_frames + 2 * lag + 64;
  def->max_starts = (kMaxSegmentFrames - kMinSegmentFrames) / 2 + 2;
  def->boundary_capacity = (3 * kMaxSegmentFrames + 2 * def->score_radius + 2 * lag) / 2 + 8;
  def->candidate_capacity = 0;  // below, once the open ends are sized
  def->end_minima_capacity = kMaxSegmentFrames / 2 + 4;
  def->start_fill_frames = kMaxSegmentFrames - kMinSegmentFrames + def->score_radius;
  def->open_end_capacity = (def->start_fill_frames + 2 * def->score_radius + 2 * lag) / 2 + 4;
  // An end's candidates are kept while it waits for confirmation and, with late_starts, while
  // it is open.
  def->candidate_capacity = def->max_starts * (def->open_end_capacity + def->score_radius / 2 + lag / 2 + 8);
  def->start_span_frames = 3 * kMaxSegmentFrames + 2 * def->score_radius + 1;
  def->max_ticks_per_push = static_cast<int>(options.max_gap_s * kClassifierFps) + 2;
  out.definition_ = std::move(def);
  return Status::kOk;
}

int StreamSegmenter::joint_count() const { return definition_ ? definition_->joint_count : 0; }
const StreamOptions& StreamSegmenter::options() const {
  static const StreamOptions kDefaults;
  return definition_ ? definition_->options : kDefaults;
}
const RoleMap& StreamSegmenter::roles() const {
  static const RoleMap kNone;
  return definition_ ? definition_->roles : kNone;
}
int StreamSegmenter::limb_count() const { return definition_ ? definition_->limb_count : 0; }
Limb StreamSegmenter::limb(int i) const {
  return definition_ && i >= 0 && i < definition_->limb_count ? definition_->limbs[i] : Limb::kRightArm;
}
int StreamSegmenter::minimum_latency_frames() const {
  if (!definition_) return 0;
  return definition_->score_radius + std::max(definition_->speed_radius + 2, definition_->feature_lag);
}

// [SECTION] Contexts

StreamContext::StreamContext() = default;
StreamContext::~StreamContext() = default;
StreamContext::StreamContext(StreamContext&&) noexcept = default;
StreamContext& StreamContext::operator=(StreamContext&&) noexcept = default;

const StreamStats& StreamContext::stats() const {
  static const StreamStats kZero;
  return state_ ? state_->stats : kZero;
}
std::size_t StreamContext::memory_bytes() const { return state_ ? state_->bytes : 0; }

namespace {

template <typename T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

void clear_stream(StreamContextState& ctx) {
  const StreamDefinition& def = *ctx.definition;
  ctx.active = false;
  ctx.tick_count = ctx.tick_base = 0;
  ctx.resampler.reset();
  ctx.have_held = false;
  ctx.previous_valid = true;
  ctx.angle = 0.f;
  ctx.warm_count = 0;
  for (int i = 0; i < def.limb_count; ++i) limb_clear(ctx.limbs[i], def);
}

}  // namespace

Status StreamSegmenter::make_context(StreamContext& out) const {
  out.state_.reset();
  if (!definition_) return Status::kInvalidArgument;
  const StreamDefinition& def = *definition_;
  auto ctx = std::make_unique<StreamContextState>();
  ctx->definition = &def;
  ctx->ticks.resize(static_cast<std::size_t>(def.max_ticks_per_push));
  ctx->warm_world.resize(static_cast<std::size_t>(def.options.scale_frames));
  ctx->warm_valid.resize(static_cast<std::size_t>(def.options.scale_frames));
  ctx->warm_scratch.resize(static_cast<std::size_t>(def.options.scale_frames));
  std::size_t bytes = bytes_of(ctx->ticks) + bytes_of(ctx->warm_world) + bytes_of(ctx->warm_valid) +
                      bytes_of(ctx->warm_scratch);
  for (int i = 0; i < def.limb_count; ++i) {
    StreamLimbState& limb = ctx->limbs[i];
    limb.limb = def.limbs[i];
    limb.samples.allocate(static_cast<std::size_t>(def.frame_capacity));
    limb.boundaries.allocate(static_cast<std::size_t>(def.boundary_capacity));
    limb.end_minima.allocate(static_cast<std::size_t>(def.end_minima_capacity));
    limb.open_ends.allocate(static_cast<std::size_t>(def.open_end_capacity));
    limb.candidates.allocate(static_cast<std::size_t>(def.candidate_capacity));
    bytes += limb.samples.capacity() * sizeof(LimbSample) + limb.boundaries.capacity() * sizeof(Boundary) +
             limb.end_minima.capacity() * sizeof(int) + limb.candidates.capacity() * sizeof(CandidateResult) +
             limb.open_ends.capacity() * sizeof(OpenEnd);
  }
  const std::size_t u = static_cast<std::size_t>(def.input_count);
  ctx->window.resize(static_cast<std::size_t>(def.window_frames));
  ctx->rows.resize(static_cast<std::size_t>(def.shift_count) * u);
  ctx->outputs.resize(static_cast<std::size_t>(def.shift_count) * kEffortOutputCount);
  if (def.evaluate_all_features) ctx->all_features.resize(static_cast<std::size_t>(FeatureBank::feature_count()));
  ctx->net_scratch.resize(shift_rows_scratch_size(*def.model, 1));
  const Status z = ctx->standardizer.set(def.model->training_mean(), def.model->training_std());
  if (z != Status::kOk) return z;
  ctx->running_mean.assign(u, 0.0);
  ctx->running_m2.assign(u, 0.0);
  // Warm the feature bank on the longest window so that later prepares reuse its storage.
  for (LimbFrame& f : ctx->window) f = LimbFrame{{0.f, 0.f, 0.f}, {0.f, -1.f, 0.f}, {0.f, -2.f, 0.f}, {0.f, 1.f, 0.f}, {0.f, -3.f, 0.f}};
  const Status warm = ctx->bank.prepare(Span<const LimbFrame>(ctx->window), def.max_shift);
  if (warm != Status::kOk) return warm;
  std::vector<float> probe(def.features.size());
  (void)ctx->bank.evaluate_selected(0, 1, Span<const int>(def.features.data(), def.features.size()), Span<float>(probe));
  bytes += bytes_of(ctx->window) + bytes_of(ctx->rows) + bytes_of(ctx->all_features) + bytes_of(ctx->outputs) + bytes_of(ctx->net_scratch) +
           2 * bytes_of(ctx->running_mean) + 2 * bytes_of(ctx->standardizer.mean) +
           static_cast<std::size_t>(def.window_frames + 2 * def.max_shift) * 12 * 1024;  // the bank, about
  ctx->start_scores.resize(static_cast<std::size_t>(std::max(def.start_span_frames, 2 * def.score_radius + 1)));
  ctx->start_minima.resize(static_cast<std::size_t>(def.boundary_capacity));
  ctx->confidence_sorted.resize(static_cast<std::size_t>(def.options.confidence_window));
  ctx->confidence_arrivals.allocate(static_cast<std::size_t>(def.options.confidence_window));
  ctx->events.allocate(static_cast<std::size_t>(def.options.event_capacity));
  bytes += bytes_of(ctx->start_scores) + bytes_of(ctx->start_minima) + 2 * bytes_of(ctx->confidence_sorted) +
           ctx->events.capacity() * sizeof(SegmentEvent) + sizeof(StreamContextState);
  ctx->bytes = bytes;
  clear_stream(*ctx);
  out.state_ = std::move(ctx);
  return Status::kOk;
}

void StreamSegmenter::reset(StreamContext& context) const {
  if (!definition_ || !context.state_ || context.state_->definition != definition_.get()) return;
  StreamContextState& ctx = *context.state_;
  clear_stream(ctx);
  ctx.stats = StreamStats{};
  ctx.has_first = false;
  ctx.scale_fixed = false;
  ctx.scale = 0.f;
  ctx.running_count = 0;
  std::fill(ctx.running_mean.begin(), ctx.running_mean.end(), 0.0);
  std::fill(ctx.running_m2.begin(), ctx.running_m2.end(), 0.0);
  (void)ctx.standardizer.set(definition_->model->training_mean(), definition_->model->training_std());
  ctx.confidence_arrivals.clear();
  ctx.events.clear();
  ctx.next_event_id = 1;
}

// [SECTION] Input frames and timestamps

namespace {

// One 30 Hz world pose into the body frame and every limb.
void body_tick(StreamContextState& ctx, const RolePose& world, bool valid) {
  const StreamDefinition& def = *ctx.definition;
  ctx.angle = facing_angle(world, def.legs_mapped, def.options.facing, ctx.angle);
  RolePose body;
  to_body_frame(world, ctx.angle, ctx.scale, body);
  for (int i = 0; i < def.limb_count; ++i) {
    StreamLimbState& limb = ctx.limbs[i];
    limb_push(ctx, limb, limb_frame(body, limb.limb), valid);
  }
}

// One 30 Hz tick: waits for the body scale (median of the first scale_frames ticks), then
// normalises.
void tick(StreamContextState& ctx, const RolePose& world, bool valid) {
  ++ctx.stats.frames30;
  ++ctx.tick_count;
  if (ctx.scale_fixed) {
    body_tick(ctx, world, valid);
    return;
  }
  const std::size_t w = static_cast<std::size_t>(ctx.warm_count++);
  ctx.warm_world[w] = world;
  ctx.warm_valid[w] = valid ? 1 : 0;
  if (ctx.warm_count < static_cast<int>(ctx.warm_world.size())) return;
  const float scale = take_body_scale(Span<const RolePose>(ctx.warm_world), Span<float>(ctx.warm_scratch));
  ctx.warm_count = 0;
  if (!(scale > 0.f)) {
    ctx.tick_base = ctx.tick_count;  // nothing gave a scale: these ticks are lost
    return;
  }
  ctx.scale = scale;
  ctx.scale_fixed = true;
  for (std::size_t k = 0; k < ctx.warm_world.size(); ++k) body_tick(ctx, ctx.warm_world[k], ctx.warm_valid[k] != 0);
}

// The stream ended: what the warm-up still holds is processed with the scale it gives, then
// every limb confirms what the end of the data allows.
void end_stream(StreamContextState& ctx) {
  const StreamDefinition& def = *ctx.definition;
  if (!ctx.scale_fixed && ctx.warm_count > 0) {
    const float scale = take_body_scale(Span<const RolePose>(ctx.warm_world.data(), static_cast<std::size_t>(ctx.warm_count)),
                                        Span<float>(ctx.warm_scratch));
    if (scale > 0.f) {
      ctx.scale = scale;
      ctx.scale_fixed = true;
      for (int k = 0; k < ctx.warm_count; ++k) body_tick(ctx, ctx.warm_world[static_cast<std::size_t>(k)], ctx.warm_valid[static_cast<std::size_t>(k)] != 0);
    }
  }
  for (int i = 0; i < def.limb_count; ++i) limb_finish(ctx, ctx.limbs[i]);
  clear_stream(ctx);
}

void start_stream(StreamContextState& ctx, double t) {
  ctx.active = true;
  ctx.stream_t0 = t;
  ctx.last_s = t;
  if (!ctx.has_first) {
    ctx.has_first = true;
    ctx.first_s = t;
  }
}

}  // namespace

Status StreamSegmenter::push(StreamContext& context, Span<const float> joint_xyz, double timestamp_s) const {
  if (!definition_ || !context.state_ || context.state_->definition != definition_.get()) {
    return Status::kInvalidArgument;
  }
  const StreamDefinition& def = *definition_;
  StreamContextState& ctx = *context.state_;
  StreamStats& stats = ctx.stats;
  ++stats.frames_pushed;
  if (joint_xyz.size() != static_cast<std::size_t>(def.joint_count) * 3) {
    ++stats.wrong_size_frames;
    return Status::kInvalidArgument;
  }
  if (!std::isfinite(timestamp_s)) {
    ++stats.nonfinite_timestamps;
    return Status::kInvalidArgument;
  }
  ctx.now_s = timestamp_s;

  RolePose pose;
  bool valid = true;
  for (int r = 0; r < kRoleCount; ++r) {
    if (def.roles.count[r] > 0) valid = role_position(def, joint_xyz, r, pose.p[r]) && valid;
  }

  if (ctx.active) {
    const double dt = timestamp_s - ctx.last_s;
    if (dt == 0.0) {
      ++stats.repeated_timestamps;
      return Status::kOk;
    }
    if (dt < 0.0 && -dt <= def.options.max_gap_s) {
      ++stats.out_of_order_timestamps;
      return Status::kOk;
    }
    if (dt < 0.0 || dt > def.options.max_gap_s) {
      // A long gap, or a clock that went back a long way: the stream ended; a new one starts.
      // Its events are confirmed now (or, for a clock that went back, at the last frame).
      ++stats.stream_restarts;
      ctx.now_s = dt > 0.0 ? timestamp_s : ctx.last_s;
      end_stream(ctx);
      ctx.now_s = timestamp_s;
    } else if (dt > 1.5 / def.native_fps) {
      stats.dropped_frames += static_cast<std::uint64_t>(std::llround(dt * def.native_fps) - 1);
    }
  }
  if (!valid) {
    ++stats.invalid_frames;
    if (!ctx.have_held) {
      ++stats.frames_before_first_valid;
      return Status::kOk;
    }
    pose = ctx.held_world;
  } else {
    ctx.held_world = pose;
    ctx.have_held = true;
  }
  if (!ctx.active) start_stream(ctx, timestamp_s);
  ctx.last_s = timestamp_s;
  ++stats.frames_accepted;

  const int n = ctx.resampler.push(timestamp_s, pose, Span<RolePose>(ctx.ticks));
  // A 30 Hz tick is real when both input frames it lies between are (body_tracks.h's rule).
  const bool tick_valid = valid && ctx.previous_valid;
  ctx.previous_valid = valid;
  for (int k = 0; k < n; ++k) tick(ctx, ctx.ticks[static_cast<std::size_t>(k)], tick_valid);
  return Status::kOk;
}

Status StreamSegmenter::finish(StreamContext& context) const {
  if (!definition_ || !context.state_ || context.state_->definition != definition_.get()) {
    return Status::kInvalidArgument;
  }
  StreamContextState& ctx = *context.state_;
  if (!ctx.active) return Status::kOk;
  ctx.now_s = ctx.last_s;
  end_stream(ctx);
  return Status::kOk;
}

int StreamSegmenter::poll(StreamContext& context, Span<SegmentEvent> out) const {
  if (!definition_ || !context.state_ || context.state_->definition != definition_.get()) return 0;
  Window<SegmentEvent>& events = context.state_->events;
  int n = 0;
  while (!events.empty() && static_cast<std::size_t>(n) < out.size()) {
    out[static_cast<std::size_t>(n++)] = events[events.first()];
    events.pop_front();
  }
  return n;
}

// [SECTION] Events

namespace stream_detail {

void emit_event(StreamContextState& ctx, const StreamLimbState& limb, const CandidateResult& c) {
  const StreamDefinition& def = *ctx.definition;
  SegmentEvent e;
  e.limb = limb.limb;
  e.start_s = ctx.stream_t0 + static_cast<double>(ctx.tick_base + c.start) / kClassifierFps;
  e.end_s = ctx.stream_t0 + static_cast<double>(ctx.tick_base + c.end) / kClassifierFps;
  e.start_frame30 = std::llround((e.start_s - ctx.first_s) * kClassifierFps);
  e.end_frame30 = std::llround((e.end_s - ctx.first_s) * kClassifierFps);
  e.start_native_frame = std::llround((e.start_s - ctx.first_s) * def.native_fps);
  e.end_native_frame = std::llround((e.end_s - ctx.first_s) * def.native_fps);
  bool finite = std::isfinite(e.start_s) && std::isfinite(e.end_s) && std::isfinite(c.deviation);
  for (int k = 0; k < kEffortOutputCount; ++k) {
    e.effort[k] = c.mean12[k];
    finite = finite && std::isfinite(c.mean12[k]);
  }
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const float* o = &c.mean12[3 * f];
    int best = 0;
    for (int k = 1; k < kEffortElementCount; ++k) best = o[k] > o[best] ? k : best;
    e.element[f] = static_cast<std::int8_t>(best);
  }
  e.deviation = c.deviation;
  e.confidence = deviation_rank(ctx, c.deviation);
  e.confirmed_s = ctx.now_s;
  e.latency_s = ctx.now_s - e.end_s;
  if (!finite || !std::isfinite(e.latency_s)) {
    ++ctx.stats.events_suppressed;
    return;
  }
  if (ctx.events.size() == static_cast<long long>(ctx.events.capacity())) ++ctx.stats.events_dropped;
  e.id = ctx.next_event_id++;
  ctx.events.push_back() = e;
  ++ctx.stats.events_confirmed;
}

}  // namespace stream_detail
}  // namespace labanseg
