/* c_stream_test: a C99 program (built with -std=c99 -pedantic -Werror) that drives liblabanseg
 * over a whole take through labanseg.h alone and checks that it gets what the C++ library gets.
 *
 *   c_stream_test MODEL PREFIX
 *
 * PREFIX.positions / .events / .segments come from plugin_reference (tests/plugin). The take is
 * streamed frame by frame (t = frame / fps, a poll after every push, finish at the end) and every
 * event must equal the C++ runtime's field for field, bit for bit, and every motion id must get
 * one STARTED, then one ENDED or CANCELLED of the same stream. Then the whole take is segmented
 * offline (labanseg_segment_take, method lma) and must give the segments of
 * make_method("lma") on the loaded take: the same bounds and limbs, Effort and confidence within
 * 1e-4 (the plugin gets float positions, the reference double forward kinematics).
 * It prints what push + poll cost per frame, wall time over the frames after a 1 s warm-up, as
 * cs_push_cost.cs does from C# (plugin_mono_86_01): run both to see the binding's share.
 * A missing PREFIX.positions (no shared data) prints SKIPPED and exits 0, or 1 under
 * LABANSEG_REQUIRE_DATA=1. Exit code 0 when everything matches. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "labanseg/labanseg.h"

static int failures = 0;

#define WARM_UP_FRAMES 120 /* 1 s at 120 Hz, left out of the cost figures (as cs_push_cost.cs) */

/* Monotonic wall time, microseconds. */
static double now_us(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e6 * (double)t.tv_sec + 1e-3 * (double)t.tv_nsec;
}

static int compare_doubles(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

/* Median, p99, max and mean of frame_us[WARM_UP_FRAMES, frames) (sorts that part). */
static void print_frame_cost(double* frame_us, size_t frames) {
  double* us = frame_us + WARM_UP_FRAMES;
  double sum = 0.0;
  size_t n, i;
  if (frames <= WARM_UP_FRAMES) return;
  n = frames - WARM_UP_FRAMES;
  for (i = 0; i < n; ++i) sum += us[i];
  qsort(us, n, sizeof *us, compare_doubles);
  printf(
      "push+poll from C, one character, %lu frames after the warm-up: median %.1f us, p99 %.1f "
      "us, max %.1f us, mean %.1f us per frame (wall time)\n",
      (unsigned long)n, us[n / 2], us[(size_t)(0.99 * (double)(n - 1))], us[n - 1],
      sum / (double)n);
}

#define EXPECT(cond, ...)           \
  do {                              \
    if (!(cond)) {                  \
      ++failures;                   \
      fprintf(stderr, "FAIL: ");    \
      fprintf(stderr, __VA_ARGS__); \
      fprintf(stderr, "\n");        \
    }                               \
  } while (0)

/* Aborts the test with the plugin's message when a call fails. */
static void check(labanseg_status status, const char* what) {
  if (status != LABANSEG_OK) {
    fprintf(stderr, "FAIL: %s: %s (%s)\n", what, labanseg_last_error_message(),
            labanseg_status_name(status));
    exit(1);
  }
}

typedef struct Take {
  uint32_t joints, frames;
  double fps;
  char** names;
  int32_t* parents;
  float* xyz;
} Take;

static int read_exact(FILE* f, void* out, size_t bytes) {
  return fread(out, 1, bytes, f) == bytes;
}

static int read_take(const char* path, Take* take) {
  FILE* f = fopen(path, "rb");
  char magic[8];
  uint32_t j;
  size_t count;
  if (f == NULL) return 0;
  memset(take, 0, sizeof *take);
  if (!read_exact(f, magic, 8) || memcmp(magic, "LSPOS001", 8) != 0 ||
      !read_exact(f, &take->joints, 4) || !read_exact(f, &take->frames, 4) ||
      !read_exact(f, &take->fps, 8) || take->joints == 0 || take->joints > LABANSEG_MAX_JOINTS) {
    fclose(f);
    return 0;
  }
  take->names = (char**)calloc(take->joints, sizeof(char*));
  take->parents = (int32_t*)calloc(take->joints, sizeof(int32_t));
  for (j = 0; j < take->joints; ++j) {
    uint32_t length = 0;
    if (!read_exact(f, &length, 4) || length > LABANSEG_MAX_JOINT_NAME) break;
    take->names[j] = (char*)calloc(length + 1, 1);
    if (!read_exact(f, take->names[j], length) || !read_exact(f, &take->parents[j], 4)) break;
  }
  count = (size_t)take->frames * take->joints * 3;
  take->xyz = (float*)malloc(count * sizeof(float));
  if (j != take->joints || take->xyz == NULL || !read_exact(f, take->xyz, count * sizeof(float))) {
    fclose(f);
    return 0;
  }
  fclose(f);
  return 1;
}

static void free_take(Take* take) {
  uint32_t j;
  for (j = 0; j < take->joints; ++j) free(take->names[j]);
  free(take->names);
  free(take->parents);
  free(take->xyz);
}

/* Reads one event line of plugin_reference (its print_event order); 0 at the end. */
static int read_event(FILE* f, labanseg_event* e) {
  double v[15];
  long long frames[4];
  int kind, stream, limb, label, element[4], k;
  unsigned id, motion;
  if (fscanf(f, "%u %u %d %d %d %d %lf %lf %lf %lf %lld %lld %lld %lld", &id, &motion, &kind,
             &stream, &limb, &label, &e->start_s, &e->end_s, &e->confirmed_s, &e->latency_s,
             &frames[0], &frames[1], &frames[2], &frames[3]) != 14) {
    return 0;
  }
  for (k = 0; k < 15; ++k) {
    if (fscanf(f, "%lf", &v[k]) != 1) return 0;
  }
  for (k = 0; k < 4; ++k) {
    if (fscanf(f, "%d", &element[k]) != 1) return 0;
  }
  e->id = id;
  e->motion = motion;
  e->kind = kind;
  e->stream = stream;
  e->limb = limb;
  e->label = label;
  e->start_frame30 = frames[0];
  e->end_frame30 = frames[1];
  e->start_native_frame = frames[2];
  e->end_native_frame = frames[3];
  for (k = 0; k < 12; ++k) e->effort[k] = (float)v[k];
  e->confidence = (float)v[12];
  e->score = (float)v[13];
  e->deviation = (float)v[14];
  for (k = 0; k < 4; ++k) e->element[k] = (int8_t)element[k];
  return 1;
}

/* Field-for-field equality (floats read back exactly: the file holds their widened values). */
static int same_event(const labanseg_event* a, const labanseg_event* b) {
  int k;
  if (a->id != b->id || a->motion != b->motion || a->kind != b->kind || a->stream != b->stream ||
      a->limb != b->limb || a->label != b->label || a->start_s != b->start_s ||
      a->end_s != b->end_s || a->confirmed_s != b->confirmed_s || a->latency_s != b->latency_s ||
      a->start_frame30 != b->start_frame30 || a->end_frame30 != b->end_frame30 ||
      a->start_native_frame != b->start_native_frame ||
      a->end_native_frame != b->end_native_frame || a->confidence != b->confidence ||
      a->score != b->score || a->deviation != b->deviation) {
    return 0;
  }
  for (k = 0; k < 12; ++k) {
    if (a->effort[k] != b->effort[k]) return 0;
  }
  for (k = 0; k < 4; ++k) {
    if (a->element[k] != b->element[k]) return 0;
  }
  return 1;
}

/* What the events said of each motion id: one STARTED first, then one ENDED or CANCELLED of
 * the same stream (checked by note_motion as events come, and by check_motions at the end). */
typedef struct Motion {
  int started, closed;
  int32_t stream;
} Motion;

typedef struct Motions {
  Motion* seen; /* seen[motion - 1] */
  size_t count, capacity;
} Motions;

static void note_motion(Motions* m, const labanseg_event* e) {
  Motion* seen;
  if (e->motion == 0) {
    EXPECT(0, "event #%u has motion id 0", e->id);
    return;
  }
  if (e->motion > m->capacity) {
    size_t capacity = m->capacity == 0 ? 64 : 2 * m->capacity;
    while (capacity < e->motion) capacity *= 2;
    m->seen = (Motion*)realloc(m->seen, capacity * sizeof(Motion));
    if (m->seen == NULL) {
      fprintf(stderr, "FAIL: out of memory\n");
      exit(1);
    }
    memset(m->seen + m->capacity, 0, (capacity - m->capacity) * sizeof(Motion));
    m->capacity = capacity;
  }
  if (e->motion > m->count) m->count = e->motion;
  seen = &m->seen[e->motion - 1];
  if (e->kind == LABANSEG_EVENT_STARTED) {
    EXPECT(seen->started == 0 && seen->closed == 0, "motion %u started twice or after its end",
           e->motion);
    ++seen->started;
    seen->stream = e->stream;
  } else {
    EXPECT(e->kind == LABANSEG_EVENT_ENDED || e->kind == LABANSEG_EVENT_CANCELLED,
           "event #%u has kind %d", e->id, e->kind);
    EXPECT(seen->started == 1, "motion %u %s before it started", e->motion,
           labanseg_event_kind_name(e->kind));
    EXPECT(seen->closed == 0, "motion %u closed twice", e->motion);
    EXPECT(seen->stream == e->stream, "motion %u changed stream", e->motion);
    ++seen->closed;
  }
}

/* After finish: every motion id 1..count was started once and closed once. */
static void check_motions(const Motions* m) {
  size_t k, open = 0;
  for (k = 0; k < m->count; ++k) {
    if (m->seen[k].started != 1 || m->seen[k].closed != 1) ++open;
  }
  EXPECT(open == 0, "%lu of %lu motions were not started once and then ended or cancelled once",
         (unsigned long)open, (unsigned long)m->count);
}

static int read_segment(FILE* f, labanseg_segment* s) {
  long long frames[4];
  double v;
  int k;
  if (fscanf(f, "%d %d %lld %lld %lld %lld %lf %lf %lf", &s->limb, &s->has_effort, &frames[0],
             &frames[1], &frames[2], &frames[3], &s->start_s, &s->end_s, &s->confidence) != 9) {
    return 0;
  }
  s->start_frame30 = frames[0];
  s->end_frame30 = frames[1];
  s->start_native_frame = frames[2];
  s->end_native_frame = frames[3];
  for (k = 0; k < 12; ++k) {
    if (fscanf(f, "%lf", &v) != 1) return 0;
    s->effort[k] = (float)v;
  }
  return 1;
}

static char* join(const char* prefix, const char* suffix) {
  char* s = (char*)malloc(strlen(prefix) + strlen(suffix) + 1);
  strcpy(s, prefix);
  strcat(s, suffix);
  return s;
}

int main(int argc, char** argv) {
  Take take;
  labanseg_model model;
  labanseg_skeleton skeleton;
  labanseg_stream stream;
  labanseg_segmentation segmentation;
  labanseg_skeleton_desc desc;
  labanseg_role_map roles;
  labanseg_event events[16], expected;
  labanseg_stream_stats stats;
  labanseg_offline_options offline;
  labanseg_segment* segments;
  FILE* f;
  char *positions_path, *events_path, *segments_path;
  size_t n, k, got = 0, matched = 0, segment_count = 0, reference_count = 0;
  size_t by_kind[3] = {0, 0, 0}, body_ended = 0;
  Motions motions = {NULL, 0, 0};
  uint32_t frame;
  int r, mismatch_reported = 0;
  double max_effort_diff = 0.0, max_confidence_diff = 0.0;
  double *frame_us, frame_time, t0;

  if (argc != 3) {
    fprintf(stderr, "usage: c_stream_test MODEL PREFIX\n");
    return 2;
  }
  positions_path = join(argv[2], ".positions");
  events_path = join(argv[2], ".events");
  segments_path = join(argv[2], ".segments");
  if (!read_take(positions_path, &take)) {
    const char* required = getenv("LABANSEG_REQUIRE_DATA");
    if (required != NULL && strcmp(required, "1") == 0) {
      fprintf(stderr, "FAIL: %s is missing or unreadable (shared data required)\n", positions_path);
      return 1;
    }
    printf("SKIPPED (no positions at %s: shared data missing)\n", positions_path);
    return 0;
  }

  EXPECT(labanseg_abi_version() == LABANSEG_ABI_VERSION, "ABI %u != header %u",
         labanseg_abi_version(), LABANSEG_ABI_VERSION);
  check(labanseg_model_load_file(argv[1], &model), "labanseg_model_load_file");
  memset(&desc, 0, sizeof desc);
  desc.struct_size = sizeof desc;
  desc.joint_count = (int32_t)take.joints;
  desc.joint_names = (const char* const*)take.names;
  desc.parents = take.parents;
  desc.native_fps = take.fps;
  check(labanseg_skeleton_create(&desc, &skeleton), "labanseg_skeleton_create");
  check(labanseg_skeleton_roles(skeleton, &roles), "labanseg_skeleton_roles");
  printf("%u joints, %u frames at %g Hz; roles:", take.joints, take.frames, take.fps);
  for (r = 0; r < LABANSEG_ROLE_COUNT; ++r) {
    if (roles.count[r] > 0) printf(" %s=%s", labanseg_role_name(r), take.names[roles.joint[r][0]]);
  }
  printf("\n");
  for (r = 0; r < LABANSEG_REQUIRED_ROLE_COUNT; ++r)
    EXPECT(roles.count[r] > 0, "role %s unmapped", labanseg_role_name(r));

  /* Stream the whole take. */
  check(labanseg_stream_create(model, skeleton, NULL, &stream), "labanseg_stream_create");
  f = fopen(events_path, "r");
  if (f == NULL) {
    fprintf(stderr, "FAIL: cannot read %s\n", events_path);
    return 1;
  }
  frame_us = (double*)calloc(take.frames + 1u, sizeof *frame_us);
  for (frame = 0; frame <= take.frames; ++frame) {
    frame_time = 0.0;
    t0 = now_us();
    if (frame < take.frames) {
      check(labanseg_stream_push(stream, take.xyz + (size_t)frame * take.joints * 3,
                                 (size_t)take.joints * 3, (double)frame / take.fps),
            "labanseg_stream_push");
    } else {
      check(labanseg_stream_finish(stream), "labanseg_stream_finish");
    }
    do {
      check(labanseg_stream_poll(stream, events, 16, sizeof(labanseg_event), &n),
            "labanseg_stream_poll");
      frame_time += now_us() - t0;
      for (k = 0; k < n; ++k) {
        const labanseg_event* e = &events[k];
        ++got;
        note_motion(&motions, e);
        if (e->kind >= 0 && e->kind <= LABANSEG_EVENT_CANCELLED) ++by_kind[e->kind];
        if (e->kind == LABANSEG_EVENT_ENDED && e->stream == LABANSEG_STREAM_BODY) ++body_ended;
        if (read_event(f, &expected) && same_event(e, &expected)) {
          ++matched;
        } else if (!mismatch_reported) {
          mismatch_reported = 1;
          fprintf(stderr, "FAIL: event #%u (%s %s %.3f-%.3f s) differs from the C++ runtime's\n",
                  e->id, labanseg_event_kind_name(e->kind), labanseg_limb_name(e->limb), e->start_s,
                  e->end_s);
        }
      }
      t0 = now_us(); /* the next poll's time, without the checks above */
    } while (frame == take.frames && n > 0);
    frame_us[frame] = frame_time;
  }
  EXPECT(!read_event(f, &expected), "the C++ runtime has more events than the plugin's %lu",
         (unsigned long)got);
  fclose(f);
  EXPECT(got > 0, "no events over the whole take");
  EXPECT(matched == got, "%lu of %lu events equal the C++ runtime's", (unsigned long)matched,
         (unsigned long)got);
  check(labanseg_stream_stats_get(stream, &stats, sizeof stats), "labanseg_stream_stats_get");
  EXPECT(stats.frames_pushed == take.frames, "stats: %llu frames pushed",
         (unsigned long long)stats.frames_pushed);
  EXPECT(stats.events_confirmed == got, "stats: %llu events confirmed",
         (unsigned long long)stats.events_confirmed);
  check_motions(&motions);
  EXPECT(body_ended > 0, "no ended event of the body stream");
  EXPECT(stats.motions_started == by_kind[LABANSEG_EVENT_STARTED] &&
             stats.motions_ended == by_kind[LABANSEG_EVENT_ENDED] &&
             stats.motions_cancelled == by_kind[LABANSEG_EVENT_CANCELLED],
         "stats: motions %llu started, %llu ended, %llu cancelled; polled %lu, %lu, %lu",
         (unsigned long long)stats.motions_started, (unsigned long long)stats.motions_ended,
         (unsigned long long)stats.motions_cancelled, (unsigned long)by_kind[0],
         (unsigned long)by_kind[1], (unsigned long)by_kind[2]);
  printf(
      "stream: %lu events, %lu equal to the C++ runtime's; %lu motions (%lu ended, %lu of them "
      "body, %lu cancelled), each started once then ended or cancelled once; %llu frames at "
      "30 Hz, %llu candidates\n",
      (unsigned long)got, (unsigned long)matched, (unsigned long)motions.count,
      (unsigned long)by_kind[LABANSEG_EVENT_ENDED], (unsigned long)body_ended,
      (unsigned long)by_kind[LABANSEG_EVENT_CANCELLED], (unsigned long long)stats.frames30,
      (unsigned long long)stats.candidates_evaluated);
  print_frame_cost(frame_us, take.frames); /* frame_us[take.frames] is finish(): left out */
  free(frame_us);
  free(motions.seen);

  /* The whole take offline. */
  memset(&offline, 0, sizeof offline);
  offline.struct_size = sizeof offline;
  offline.method = "lma";
  check(labanseg_segment_take(model, skeleton, take.xyz, (size_t)take.frames * take.joints * 3,
                              take.frames, &offline, &segmentation),
        "labanseg_segment_take");
  check(labanseg_segmentation_count(segmentation, &segment_count), "labanseg_segmentation_count");
  segments = (labanseg_segment*)calloc(segment_count + 1, sizeof(labanseg_segment));
  check(
      labanseg_segmentation_get(segmentation, 0, segment_count, segments, sizeof(labanseg_segment)),
      "labanseg_segmentation_get");
  f = fopen(segments_path, "r");
  if (f == NULL) {
    fprintf(stderr, "FAIL: cannot read %s\n", segments_path);
    return 1;
  }
  for (;;) {
    labanseg_segment ref;
    const labanseg_segment* s;
    if (!read_segment(f, &ref)) break;
    if (reference_count >= segment_count) {
      ++reference_count;
      continue;
    }
    s = &segments[reference_count++];
    EXPECT(s->limb == ref.limb && s->start_frame30 == ref.start_frame30 &&
               s->end_frame30 == ref.end_frame30 &&
               s->start_native_frame == ref.start_native_frame &&
               s->end_native_frame == ref.end_native_frame && s->has_effort == ref.has_effort &&
               s->start_s == ref.start_s && s->end_s == ref.end_s,
           "segment %lu: %s %lld-%lld, reference %s %lld-%lld", (unsigned long)reference_count,
           labanseg_limb_name(s->limb), (long long)s->start_frame30, (long long)s->end_frame30,
           labanseg_limb_name(ref.limb), (long long)ref.start_frame30, (long long)ref.end_frame30);
    for (k = 0; k < 12; ++k) {
      const double d = fabs((double)s->effort[k] - (double)ref.effort[k]);
      if (d > max_effort_diff) max_effort_diff = d;
    }
    if (fabs(s->confidence - ref.confidence) > max_confidence_diff)
      max_confidence_diff = fabs(s->confidence - ref.confidence);
  }
  fclose(f);
  EXPECT(segment_count > 0, "no offline segments");
  EXPECT(reference_count == segment_count, "%lu offline segments, the reference has %lu",
         (unsigned long)segment_count, (unsigned long)reference_count);
  EXPECT(max_effort_diff <= 1e-4, "Effort differs from the reference by %g", max_effort_diff);
  EXPECT(max_confidence_diff <= 1e-4, "confidence differs from the reference by %g",
         max_confidence_diff);
  printf(
      "offline lma: %lu segments, as the reference; max |Effort diff| %.3g, max |confidence diff| "
      "%.3g\n",
      (unsigned long)segment_count, max_effort_diff, max_confidence_diff);

  free(segments);
  check(labanseg_segmentation_free(segmentation), "labanseg_segmentation_free");
  check(labanseg_stream_free(stream), "labanseg_stream_free");
  check(labanseg_skeleton_free(skeleton), "labanseg_skeleton_free");
  check(labanseg_model_free(model), "labanseg_model_free");
  free_take(&take);
  free(positions_path);
  free(events_path);
  free(segments_path);
  printf("%s\n", failures == 0 ? "c_stream_test: OK" : "c_stream_test: FAILED");
  return failures == 0 ? 0 : 1;
}
