/* consumer_c: uses the installed liblabanseg through <labanseg/labanseg.h> only. Describes a CMU
 * skeleton, reads the role map back, streams 6 s of a synthetic right-arm reach at 120 Hz,
 * prints what came back (events by kind, the body stream's ended ones as a game would act on
 * them). Exit code 0 when every call succeeded and the roles were mapped. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <labanseg/labanseg.h>

#define CHECK(call)                                                       \
  do {                                                                    \
    if ((call) != LABANSEG_OK) {                                          \
      fprintf(stderr, "consumer_c: %s\n", labanseg_last_error_message()); \
      return 1;                                                           \
    }                                                                     \
  } while (0)

static const char* const names[] = {"root",    "lowerback", "thorax",   "head",    "lhumerus",
                                    "lradius", "lwrist",    "rhumerus", "rradius", "rwrist"};
static const float rest[10][3] = {
    {0, 1.0f, 0},     {0, 1.1f, 0},    {0, 1.4f, 0},      {0, 1.7f, 0},      {0.2f, 1.45f, 0},
    {0.2f, 1.15f, 0}, {0.2f, 0.9f, 0}, {-0.2f, 1.45f, 0}, {-0.2f, 1.15f, 0}, {-0.2f, 0.9f, 0}};

/* Counts an event by kind; the body stream's ended events are what game code acts on. */
static void count(const labanseg_event* e, size_t* started, size_t* ended, size_t* cancelled,
                  size_t* body_ended) {
  if (e->kind == LABANSEG_EVENT_STARTED) ++*started;
  if (e->kind == LABANSEG_EVENT_CANCELLED) ++*cancelled;
  if (e->kind != LABANSEG_EVENT_ENDED) return;
  ++*ended;
  if (e->stream == LABANSEG_STREAM_BODY) ++*body_ended;
}

int main(int argc, char** argv) {
  labanseg_model model;
  labanseg_skeleton skeleton;
  labanseg_stream stream;
  labanseg_skeleton_desc desc;
  labanseg_role_map roles;
  labanseg_event events[8];
  labanseg_stream_stats stats;
  float xyz[30];
  size_t n, k, total = 0, started = 0, ended = 0, cancelled = 0, body_ended = 0;
  int f, r;
  if (argc != 2 || labanseg_abi_version() != LABANSEG_ABI_VERSION) return 1;
  CHECK(labanseg_model_load_file(argv[1], &model));
  memset(&desc, 0, sizeof desc);
  desc.struct_size = sizeof desc;
  desc.joint_count = 10;
  desc.joint_names = names;
  desc.native_fps = 120.0;
  CHECK(labanseg_skeleton_create(&desc, &skeleton));
  CHECK(labanseg_skeleton_roles(skeleton, &roles));
  for (r = 0; r < LABANSEG_REQUIRED_ROLE_COUNT; ++r) {
    if (roles.count[r] == 0) {
      fprintf(stderr, "consumer_c: role %s unmapped\n", labanseg_role_name(r));
      return 1;
    }
  }
  CHECK(labanseg_stream_create(model, skeleton, NULL, &stream));
  for (f = 0; f < 720; ++f) {
    const float s = (float)sin(f / 120.0 * 3.0);
    memcpy(xyz, rest, sizeof xyz);
    xyz[3 * 8 + 2] = 0.3f * s; /* right elbow and wrist reach forward and back */
    xyz[3 * 9 + 2] = 0.6f * s;
    xyz[3 * 9 + 1] += 0.4f * s * s;
    CHECK(labanseg_stream_push(stream, xyz, 30, f / 120.0));
    do {
      CHECK(labanseg_stream_poll(stream, events, 8, sizeof(labanseg_event), &n));
      for (k = 0; k < n; ++k) count(&events[k], &started, &ended, &cancelled, &body_ended);
      total += n;
    } while (n > 0);
  }
  CHECK(labanseg_stream_finish(stream));
  do {
    CHECK(labanseg_stream_poll(stream, events, 8, sizeof(labanseg_event), &n));
    for (k = 0; k < n; ++k) count(&events[k], &started, &ended, &cancelled, &body_ended);
    total += n;
  } while (n > 0);
  CHECK(labanseg_stream_stats_get(stream, &stats, sizeof stats));
  printf(
      "consumer_c: liblabanseg %s (ABI %u): wrist=%s, %llu frames at 30 Hz, %lu events (%lu "
      "started, %lu ended, %lu cancelled; %lu body motions ended)\n",
      labanseg_version_string(), labanseg_abi_version(),
      names[roles.joint[LABANSEG_ROLE_RIGHT_WRIST][0]], (unsigned long long)stats.frames30,
      (unsigned long)total, (unsigned long)started, (unsigned long)ended, (unsigned long)cancelled,
      (unsigned long)body_ended);
  CHECK(labanseg_stream_free(stream));
  CHECK(labanseg_skeleton_free(skeleton));
  CHECK(labanseg_model_free(model));
  return stats.frames30 > 0 ? 0 : 1;
}
