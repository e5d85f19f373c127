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
  if (!(o.pruned_speed_threshold > 0.0) || !std::isfinite(o.pruned_speed_threshold))
    return bad("pruned_speed_threshold must be > 0 body units/s");
  if (!(o.speed_sigma_s >= 0.0 && o.speed_sigma_s <= 0.5)) return bad("speed_sigma_s must be in [0, 0.5] s");
  if (o.limbs != 0 && o.limbs != 2 && o.limbs != 4)
    return bad("limbs must be 0 (all mapped), 2 (arms) or 4 (arms and legs)");
  for (double w : o.weights) {
    if (!std::isfinite(w)) return bad("weights must be finite");
  }
  if (!std::isfinite(o.select_threshold)) return bad("select_threshold must be finite");
  if (!(o.min_peak_speed >= 0.0) || !std::isfinite(o.min_peak_speed)) return bad("min_peak_speed must be >= 0 body units/s");
  if (!(o.length_prior_s > 0.0) || !std::isfinite(o.length_prior_s)) return bad("length_prior_s must be > 0 s");
  if (o.commit_delay_frames < 0 || o.commit_delay_frames > 300) return bad("commit_delay_frames must be in [0, 300]");
  if (!(o.ranges_per_second >= 0.0) || !std::isfinite(o.ranges_per_second))
    return bad("ranges_per_second must be >= 0 (0 = no budget)");
  if (o.effort_window_frames < 0 || o.effort_window_frames > 60) return bad("effort_window_frames must be in [0, 60]");
  if (o.effort_after_frames < 0 || o.effort_after_frames > o.effort_window_frames)
    return bad("effort_after_frames must be in [0, effort_window_frames]");
  if (!o.limb_streams && !o.body_stream) return bad("limb_streams and body_stream are both off: nothing to report");
  if (o.scale_frames < 1 || o.scale_frames > 3000) return bad("scale_frames must be in [1, 3000]");
  if (!(o.max_gap_s > 0.0 && o.max_gap_s <= 10.0)) return bad("max_gap_s must be in (0, 10] s");
  if (o.event_capacity < 1 || o.event_capacity > 65536) return bad("event_capacity must be in [1, 65536]");
  if (o.confidence_window < 1 || o.confidence_window > (1 << 20))
    return bad("confidence_window must be in [1, 1048576]");
  if (o.running_warmup_candidates < 1) return bad("running_warmup_candidates must be >= 1");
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
  const int needed = options.limbs == 4 ? kRoleCount : kRequiredRoleCount;  // 0: legs when mapped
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
  def->limb_count = options.limbs != 0 ? options.limbs : (def->legs_mapped ? 4 : 2);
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
  def->feature_lag = def->max_shift + 2;
  def->effort_window = options.effort_window_frames;
  def->effort_after = options.effort_window_frames > 0 ? options.effort_after_frames : 0;
  def->effort_shortest = std::max(2 * def->max_shift + 2, (def->effort_window + 1) / 2);
  def->ready_lag = def->feature_lag + def->effort_after;
  def->weights = options.weights;
  if (def->effort_window == 0) {  // no Effort windows: the terms are 0 for every candidate
    def->weights[static_cast<std::size_t>(PairTerm::kEffortChange)] = 0.0;
    def->weights[static_cast<std::size_t>(PairTerm::kEffortContrast)] = 0.0;
  }

  // Capacities. A frame's boundary status is decided speed_lag frames after it; the feature
  // window of an end reaches 100 frames back plus the lag; minima of the speed are >= 2 frames
  // apart, so 100 frames hold at most 51 boundaries. The decoders keep a longest segment, the
  // commit delay and the lags behind their frontier; a limb's scored candidates are kept as long.
  const int speed_lag = def->speed_radius + 2;
  const int lag = std::max(speed_lag, def->ready_lag);
  def->window_frames = kMaxSegmentFrames + def->effort_window + def->effort_after + 2 * def->feature_lag + 2;
  def->frame_capacity = def->window_frames + 2 * lag + 64;
  def->max_starts = (kMaxSegmentFrames - kMinSegmentFrames) / 2 + 2;
  def->boundary_capacity = (2 * kMaxSegmentFrames + def->effort_window + 2 * lag) / 2 + 8;
  // A decoder forgets its oldest eighth when full: what it forgets must lie a longest segment
  // behind the commit horizon.
  def->decoder_frames = (8 * (2 * kMaxSegmentFrames + options.commit_delay_frames + 2 * lag)) / 7 + 8;
  def->candidate_capacity = def->max_starts * (def->decoder_frames / 2 + lag + 8);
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
  return std::max(definition_->speed_radius + 2, definition_->ready_lag) + definition_->options.commit_delay_frames;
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
  limb_clear(ctx.pelvis, def);
  decoders_clear(ctx);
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
    limb.candidates.allocate(static_cast<std::size_t>(def.candidate_capacity));
    limb.crossings.allocate(static_cast<std::size_t>(def.boundary_capacity));
    const Status d = limb.decoder.allocate(def.decoder_frames, def.candidate_capacity);
    if (d != Status::kOk) return d;
    bytes += limb.samples.capacity() * sizeof(LimbSample) + limb.boundaries.capacity() * sizeof(Boundary) +
             limb.candidates.capacity() * sizeof(long long) +
             static_cast<std::size_t>(def.decoder_frames) * 40 + static_cast<std::size_t>(def.candidate_capacity) * sizeof(DecodedInterval);
  }
  ctx->pelvis.samples.allocate(static_cast<std::size_t>(def.frame_capacity));
  ctx->body_speed.allocate(static_cast<std::size_t>(def.frame_capacity));
  const std::size_t all_candidates = static_cast<std::size_t>(def.limb_count) * static_cast<std::size_t>(def.candidate_capacity);
  ctx->scored.allocate(all_candidates);
  ctx->queue.allocate(static_cast<std::size_t>(def.limb_count) * static_cast<std::size_t>(def.boundary_capacity));
  const Status body = ctx->body_decoder.allocate(def.decoder_frames, static_cast<int>(all_candidates));
  if (body != Status::kOk) return body;
  ctx->gather.resize(static_cast<std::size_t>(def.limb_count) * static_cast<std::size_t>(def.max_starts));
  ctx->committed.resize(static_cast<std::size_t>(def.decoder_frames));
  bytes += ctx->pelvis.samples.capacity() * sizeof(LimbSample) + ctx->body_speed.capacity() * sizeof(double) +
           ctx->scored.capacity() * sizeof(ScoredCandidate) + ctx->queue.capacity() * sizeof(QueuedBoundary) +
           static_cast<std::size_t>(def.decoder_frames) * 40 + all_candidates * sizeof(DecodedInterval) +
           bytes_of(ctx->gather) + bytes_of(ctx->committed);
  const std::size_t u = static_cast<std::size_t>(def.input_count);
  ctx->window.resize(static_cast<std::size_t>(def.window_frames));
  ctx->rows.resize(static_cast<std::size_t>(def.shift_count) * u);
  ctx->outputs.resize(static_cast<std::size_t>(def.shift_count) * kEffortOutputCount);
  if (def.evaluate_all_features) ctx->all_features.resize(static_cast<std::size_t>(FeatureBank::feature_count()));
  ctx->net_scratch.resize(shift_rows_scratch_size(*def.model, 1));
  const Status z = ctx->candidate_inputs.reset(*def.model);
  if (z != Status::kOk) return z;
  (void)ctx->window_inputs.reset(*def.model);
  bytes += ctx->candidate_inputs.bytes() + ctx->window_inputs.bytes();
  // Warm the feature bank on the longest window so that later prepares reuse its storage.
  for (LimbFrame& f : ctx->window) f = LimbFrame{{0.f, 0.f, 0.f}, {0.f, -1.f, 0.f}, {0.f, -2.f, 0.f}, {0.f, 1.f, 0.f}, {0.f, -3.f, 0.f}};
  const Status warm = ctx->bank.prepare(Span<const LimbFrame>(ctx->window), def.max_shift);
  if (warm != Status::kOk) return warm;
  std::vector<float> probe(def.features.size());
  (void)ctx->bank.evaluate_selected(0, 1, Span<const int>(def.features.data(), def.features.size()), Span<float>(probe));
  bytes += bytes_of(ctx->window) + bytes_of(ctx->rows) + bytes_of(ctx->all_features) + bytes_of(ctx->outputs) + bytes_of(ctx->net_scratch) +

           static_cast<std::size_t>(def.window_frames + 2 * def.max_shift) * 12 * 1024;  // the bank, about
  ctx->confidence_sorted.resize(static_cast<std::size_t>(def.options.confidence_window));
  ctx->confidence_arrivals.allocate(static_cast<std::size_t>(def.options.confidence_window));
  ctx->events.allocate(static_cast<std::size_t>(def.options.event_capacity));
  bytes += 2 * bytes_of(ctx->confidence_sorted) +
           ctx->events.capacity() * sizeof(SegmentEvent) + sizeof(StreamContextState);
  ctx->bytes = bytes;
  ctx->moments = def.options.term_prior;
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
  (void)ctx.candidate_inputs.reset(*definition_->model);
  (void)ctx.window_inputs.reset(*definition_->model);
  ctx.confidence_arrivals.clear();
  ctx.events.clear();
  ctx.next_event_id = 1;
  ctx.next_motion_id = 1;
  ctx.moments = definition_->options.term_prior;
}

// [SECTION] Input frames and timestamps

namespace {

// The whole body's speed of the frames every limb and the pelvis have a smoothed speed for:
// the fastest end effector (body frame) or the pelvis' world travel (method_lma.cpp's
// whole_body_speed()).
void update_body_speed(StreamContextState& ctx) {
  const StreamDefinition& def = *ctx.definition;
  long long known = ctx.pelvis.smooth_count;
  for (int i = 0; i < def.limb_count; ++i) known = std::min(known, ctx.limbs[i].smooth_count);
  while (ctx.body_speed.end() < known) {
    const long long f = ctx.body_speed.end();
    double v = ctx.pelvis.samples[f].smooth_speed;
    for (int i = 0; i < def.limb_count; ++i) v = std::max(v, ctx.limbs[i].samples[f].smooth_speed);
    ctx.body_speed.push_back() = v;
  }
}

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
  LimbFrame pelvis{};
  pelvis.distal = world.p[static_cast<int>(JointRole::kPelvis)] * (1.f / ctx.scale);
  pelvis_push(ctx, pelvis, valid);
  update_body_speed(ctx);
}

// The ticks that waited for the body scale, through the limbs. Their candidates wait in the
// queue for the pushes' budgets, unless the warm-up is longer than the rings can hold: then
// each tick's are scored and decoded before the next (one long push, once per stream).
void replay_warm_up(StreamContextState& ctx, std::size_t count) {
  const bool drain = count > static_cast<std::size_t>(ctx.definition->frame_capacity / 2);
  for (std::size_t k = 0; k < count; ++k) {
    body_tick(ctx, ctx.warm_world[k], ctx.warm_valid[k] != 0);
    if (drain) {
      long long all = -1;
      evaluate_queue(ctx, all);
      decode(ctx, false);
    }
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
  replay_warm_up(ctx, ctx.warm_world.size());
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
      replay_warm_up(ctx, static_cast<std::size_t>(ctx.warm_count));
    }
  }
  if (ctx.scale_fixed) {
    for (int i = 0; i < def.limb_count; ++i) limb_finish(ctx, ctx.limbs[i]);
    pelvis_finish(ctx);
    update_body_speed(ctx);
    long long all = -1;
    evaluate_queue(ctx, all);
    decode(ctx, true);
  }
  clear_stream(ctx);
}

// The ranges this push may compute (StreamOptions::ranges_per_second over the time since the
// previous push, `dt` s; what a push leaves unspent is not kept), then the decoders.
void work(StreamContextState& ctx, double dt) {
  const double rate = ctx.definition->options.ranges_per_second;
  if (rate <= 0.0) {
    long long all = -1;
    evaluate_queue(ctx, all);
  } else {
    ctx.budget = std::min(ctx.budget, 1.0) + rate * dt;  // a fraction carries, so 1 range a push adds up
    const long long whole = static_cast<long long>(ctx.budget);
    long long left = whole;
    evaluate_queue(ctx, left);
    ctx.budget -= static_cast<double>(whole - left);
  }
  decode(ctx, false);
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
  // Seconds since the previous accepted push (the work budget's share), 0 for a stream's first.
  const double since = ctx.active ? std::min(std::max(0.0, timestamp_s - ctx.last_s), def.options.max_gap_s) : 0.0;
  if (!ctx.active) start_stream(ctx, timestamp_s);
  ctx.last_s = timestamp_s;
  ++stats.frames_accepted;

  const int n = ctx.resampler.push(timestamp_s, pose, Span<RolePose>(ctx.ticks));
  // A 30 Hz tick is real when both input frames it lies between are (body_tracks.h's rule).
  const bool tick_valid = valid && ctx.previous_valid;
  ctx.previous_valid = valid;
  for (int k = 0; k < n; ++k) tick(ctx, ctx.ticks[static_cast<std::size_t>(k)], tick_valid);
  work(ctx, since);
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

void emit_event(StreamContextState& ctx, SegmentEvent& e, int start, int end) {
  const StreamDefinition& def = *ctx.definition;
  e.start_s = ctx.stream_t0 + static_cast<double>(ctx.tick_base + start) / kClassifierFps;
  e.end_s = ctx.stream_t0 + static_cast<double>(ctx.tick_base + end) / kClassifierFps;
  e.start_frame30 = std::llround((e.start_s - ctx.first_s) * kClassifierFps);
  e.end_frame30 = std::llround((e.end_s - ctx.first_s) * kClassifierFps);
  e.start_native_frame = std::llround((e.start_s - ctx.first_s) * def.native_fps);
  e.end_native_frame = std::llround((e.end_s - ctx.first_s) * def.native_fps);
  e.confirmed_s = ctx.now_s;
  e.latency_s = ctx.now_s - e.end_s;
  bool finite = std::isfinite(e.start_s) && std::isfinite(e.end_s) && std::isfinite(e.deviation) &&
                std::isfinite(e.score) && std::isfinite(e.latency_s);
  for (int k = 0; k < kEffortOutputCount; ++k) finite = finite && std::isfinite(e.effort[k]);
  if (!finite) {
    ++ctx.stats.events_suppressed;
    return;
  }
  if (ctx.events.size() == static_cast<long long>(ctx.events.capacity())) ++ctx.stats.events_dropped;
  e.id = ctx.next_event_id++;
  ctx.events.push_back() = e;
  ++ctx.stats.events_confirmed;
}

}  // namespace stream_detail

const char* segment_event_kind_name(SegmentEventKind kind) {
  switch (kind) {
    case SegmentEventKind::kStarted: return "started";
    case SegmentEventKind::kEnded: return "ended";
    case SegmentEventKind::kCancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace labanseg
