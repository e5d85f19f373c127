/* labanseg.h — the labanseg plugin's C ABI (C99; docs/plugin.md is the guide).
 *
 * What an engine binds (Unity P/Invoke, Unreal, Godot GDExtension, Python ctypes, in-house
 * engines): load a trained Effort model, describe a skeleton and read back which joints feed
 * the method's roles, create one stream per character, push its joint world positions every
 * tick, poll the segment events the stream decided (plain structs, as the C++ runtime's
 * labanseg::SegmentEvent), and, for tools, segment a whole take offline with the same method
 * the `labanseg segment` command runs.
 *
 *   labanseg_model m;        labanseg_model_load_file("effort.lsm", &m);
 *   labanseg_skeleton_desc d = {sizeof d, joint_count, names, parents, 120.0, NULL};
 *   labanseg_skeleton s;     labanseg_skeleton_create(&d, &s);
 *   labanseg_stream c;       labanseg_stream_create(m, s, NULL, &c);
 *   every tick:  labanseg_stream_push(c, xyz, 3 * joint_count, t);
 *                labanseg_stream_poll(c, events, 16, sizeof(labanseg_event), &n);
 *                for each event e:
 *                  if (e.stream == LABANSEG_STREAM_BODY && e.kind == LABANSEG_EVENT_ENDED)
 *                    act on the motion [e.start_s, e.end_s] with e.element[], e.confidence;
 *   labanseg_stream_free(c); labanseg_skeleton_free(s); labanseg_model_free(m);
 *
 * What game code sees: each motion (id e.motion) gets a STARTED (provisional, as early as the
 * limb's speed shows it: a cue, not a decision), then exactly one ENDED (final span, Effort and
 * confidence, never revised) or CANCELLED (retracts the STARTED). Act on ENDED events of the
 * body stream (the segments `labanseg segment` gives offline, no two overlapping), or of the
 * limb stream for per-limb reactions (one arm's motion while the other moves). An ENDED comes
 * about 0.33 s after the motion's end at the defaults (labanseg_stream_minimum_latency_s).
 *
 * Conventions
 * - Every function returns a labanseg_status (LABANSEG_OK = 0) unless it is a pure query of a
 *   constant. On failure, labanseg_last_error_message() holds one line naming the function and
 *   what was wrong; both it and labanseg_last_error() are per thread and describe the latest
 *   call of that thread that returns a status (a successful call clears them).
 * - Nothing crosses the boundary but C types: no C++ exceptions (every one is caught and turned
 *   into a status), no ownership of caller memory (every input is read during the call only,
 *   every output is written into caller memory).
 * - Handles are opaque 64-bit values, never pointers: a null (id 0), freed or never-created
 *   handle, or a handle of another kind, gives LABANSEG_ERROR_INVALID_HANDLE, never a crash;
 *   ids are not reused. Freeing a null handle is a no-op (LABANSEG_OK); freeing twice is an error.
 * - Objects keep what they need alive: a stream keeps its model and skeleton, so freeing those
 *   while streams exist is allowed (the memory goes when the last user is freed).
 * - Structs passed in start with `struct_size` (set it to sizeof the struct); structs written out
 *   take their size as an argument. A size this library does not know is
 *   LABANSEG_ERROR_INVALID_ARGUMENT: a binding compiled against another layout fails loudly.
 * - Threads: every function may be called from any thread. Calls on one stream are serialised
 *   by the stream; different streams run in parallel (one thread per character is the intent).
 * - Allocation: creating objects allocates; labanseg_stream_push/poll/finish do not (the C++
 *   runtime's guarantee), apart from setting an error message, which uses a fixed buffer.
 * - Units: positions in any length unit (the body scale normalises), Y up; times in seconds;
 *   "frame30" counts 30 Hz classifier frames, "native frame" frames of the input's rate.
 */
#ifndef LABANSEG_LABANSEG_H
#define LABANSEG_LABANSEG_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#if defined(LABANSEG_BUILDING_PLUGIN)
#define LABANSEG_API __declspec(dllexport)
#else
#define LABANSEG_API __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define LABANSEG_API __attribute__((visibility("default")))
#else
#define LABANSEG_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The ABI this header describes. labanseg_abi_version() returns the library's; refuse to run
 * when they differ. Bumped on any incompatible change of a function or struct. */
#define LABANSEG_ABI_VERSION 2u

/* [SECTION] Status and errors ------------------------------------------------------------- */

typedef enum labanseg_status {
  LABANSEG_OK = 0,
  LABANSEG_ERROR_INVALID_ARGUMENT = 1, /* a null pointer, a wrong size, a value out of range */
  LABANSEG_ERROR_INVALID_HANDLE = 2,   /* a null, freed, unknown or other-kind handle */
  LABANSEG_ERROR_MISSING_ROLE = 3,     /* a role the method needs is mapped to no joint */
  LABANSEG_ERROR_CORRUPT_DATA = 4,     /* not a model file, a bad checksum or structure */
  LABANSEG_ERROR_VERSION_MISMATCH = 5, /* a model of another format version or feature bank */
  LABANSEG_ERROR_BUFFER_TOO_SMALL = 6, /* an output buffer cannot hold the result */
  LABANSEG_ERROR_IO = 7,               /* a file cannot be opened or read */
  LABANSEG_ERROR_OUT_OF_MEMORY = 8,
  LABANSEG_ERROR_INTERNAL = 9 /* an unexpected failure inside labanseg (a bug) */
} labanseg_status;

/* LABANSEG_ABI_VERSION of the library. */
LABANSEG_API uint32_t labanseg_abi_version(void);
/* The library's release, e.g. "0.1.0". Static storage, never NULL. */
LABANSEG_API const char* labanseg_version_string(void);
/* The status of this thread's latest status-returning call. */
LABANSEG_API labanseg_status labanseg_last_error(void);
/* One line saying what this thread's latest failing call met, e.g. "labanseg_stream_push:
 * joint_xyz holds 90 floats, expected 93 (31 joints x 3)"; "" after a success. Thread-local
 * storage, valid until this thread's next labanseg call; never NULL. */
LABANSEG_API const char* labanseg_last_error_message(void);
/* "ok", "invalid argument", ... Static storage, never NULL (unknown codes: "unknown status"). */
LABANSEG_API const char* labanseg_status_name(labanseg_status status);

/* [SECTION] Handles ----------------------------------------------------------------------- */

/* An Effort model. */
typedef struct labanseg_model {
  uint64_t id;
} labanseg_model;
/* A skeleton description with its role map. */
typedef struct labanseg_skeleton {
  uint64_t id;
} labanseg_skeleton;
/* One character's live stream. */
typedef struct labanseg_stream {
  uint64_t id;
} labanseg_stream;
/* The segments of one offline run. */
typedef struct labanseg_segmentation {
  uint64_t id;
} labanseg_segmentation;

/* [SECTION] Model ------------------------------------------------------------------------- */

/* Largest model file or blob accepted, bytes. */
#define LABANSEG_MAX_MODEL_BYTES (512u * 1024u * 1024u)

/* Reads a trained Effort model (the LSEFFORT v1 file `labanseg train` writes, e.g.
 * assets/models/effort.lsm). IO when the file cannot be read; CORRUPT_DATA for a file that is
 * not a model (bad magic, truncated, checksum) with the byte offset in the message;
 * VERSION_MISMATCH for another format version or a model built for another feature bank. */
LABANSEG_API labanseg_status labanseg_model_load_file(const char* path, labanseg_model* out);
/* The same from `size` bytes in memory (copied; the caller keeps ownership of `bytes`). */
LABANSEG_API labanseg_status labanseg_model_load_memory(const void* bytes, size_t size,
                                                        labanseg_model* out);
/* The model's description (UTF-8, NUL-terminated) into `buffer` of `capacity` bytes;
 * `out_length` (optional) gets its length without the NUL. BUFFER_TOO_SMALL (with the text
 * truncated, still terminated) when it does not fit. buffer may be NULL when capacity is 0. */
LABANSEG_API labanseg_status labanseg_model_description(labanseg_model model, char* buffer,
                                                        size_t capacity, size_t* out_length);
LABANSEG_API labanseg_status labanseg_model_free(labanseg_model model);

/* [SECTION] Skeleton and roles ------------------------------------------------------------ */

/* The joints the method reads (the runtime's labanseg::JointRole, in this order). */
typedef enum labanseg_role {
  LABANSEG_ROLE_STERNUM = 0,
  LABANSEG_ROLE_HEAD,
  LABANSEG_ROLE_PELVIS,
  LABANSEG_ROLE_LEFT_SHOULDER,
  LABANSEG_ROLE_LEFT_ELBOW,
  LABANSEG_ROLE_LEFT_WRIST,
  LABANSEG_ROLE_RIGHT_SHOULDER,
  LABANSEG_ROLE_RIGHT_ELBOW,
  LABANSEG_ROLE_RIGHT_WRIST,
  /* optional, for whole-body limbs (limbs = 4) */
  LABANSEG_ROLE_LEFT_HIP,
  LABANSEG_ROLE_LEFT_KNEE,
  LABANSEG_ROLE_LEFT_ANKLE,
  LABANSEG_ROLE_RIGHT_HIP,
  LABANSEG_ROLE_RIGHT_KNEE,
  LABANSEG_ROLE_RIGHT_ANKLE
} labanseg_role;
#define LABANSEG_ROLE_COUNT 15
#define LABANSEG_REQUIRED_ROLE_COUNT 9 /* roles 0..8 must be mapped */
#define LABANSEG_MAX_JOINTS_PER_ROLE 4 /* a role may be the mean of up to 4 joints (markers) */
#define LABANSEG_MAX_JOINTS 4096
#define LABANSEG_MAX_JOINT_NAME 256 /* bytes, without the NUL */

/* Which joints feed each role: joint[r][k] for k < count[r] are joint indices; count[r] = 0 for
 * an unmapped role; unused slots hold -1. */
typedef struct labanseg_role_map {
  int32_t joint[LABANSEG_ROLE_COUNT][LABANSEG_MAX_JOINTS_PER_ROLE];
  int32_t count[LABANSEG_ROLE_COUNT];
} labanseg_role_map;

/* "sternum", "left_wrist", ... (the names role-map files use); "" for an unknown role. */
LABANSEG_API const char* labanseg_role_name(int32_t role);

typedef struct labanseg_skeleton_desc {
  uint32_t struct_size;           /* sizeof(labanseg_skeleton_desc) */
  int32_t joint_count;            /* 1 .. LABANSEG_MAX_JOINTS */
  const char* const* joint_names; /* joint_count NUL-terminated names, in push() order */
  const int32_t* parents;         /* joint_count parents (-1 = root) or NULL (none known) */
  double native_fps;              /* the input's nominal rate, Hz, in (0, 1000] */
  const labanseg_role_map* roles; /* roles it maps win over detection; NULL = detect all */
} labanseg_skeleton_desc;

/* Copies the description and maps roles: detected from joint names (CMU ASF: thorax, lhumerus,
 * lradius, lwrist; BVH: LeftArm, LeftForeArm, LeftHand, `mixamorig:` or any `ns:` prefix;
 * Plug-in Gait markers STRN, CLAV, LSHO, LELB, LWRA/LWRB ...), with `roles` winning where it maps.
 * Succeeds even when required roles stay unmapped (read them back with labanseg_skeleton_roles;
 * creating a stream then fails with MISSING_ROLE). INVALID_ARGUMENT for a bad struct_size,
 * count, name (NULL, empty, too long, duplicate), parent (out of range, itself, a cycle), rate, or
 * a role map naming joints out of range. */
LABANSEG_API labanseg_status labanseg_skeleton_create(const labanseg_skeleton_desc* desc,
                                                      labanseg_skeleton* out);
/* The role map in use (explicit + detected). */
LABANSEG_API labanseg_status labanseg_skeleton_roles(labanseg_skeleton skeleton,
                                                     labanseg_role_map* out);
LABANSEG_API labanseg_status labanseg_skeleton_joint_count(labanseg_skeleton skeleton,
                                                           int32_t* out);
LABANSEG_API labanseg_status labanseg_skeleton_free(labanseg_skeleton skeleton);

/* [SECTION] Stream ------------------------------------------------------------------------ */

/* The runtime's labanseg::StreamOptions (stream_segmenter.h; docs/runtime.md explains each), the
 * options a game tunes. The rest (pair weights, term prior, standardisation, facing, confidence
 * window) keep the runtime's defaults. Counts of frames are 30 Hz classifier frames. */
typedef struct labanseg_stream_options {
  uint32_t struct_size;          /* sizeof(labanseg_stream_options) */
  int32_t limbs;                 /* 0 (default): arms and legs when the legs are mapped, else the
                                    arms; 2: the arms; 4: arms and legs (leg roles must be mapped) */
  int32_t limb_streams;          /* 1 (default): per-limb decoders (LABANSEG_STREAM_LIMB events) */
  int32_t body_stream;           /* 1 (default): the body decoder (LABANSEG_STREAM_BODY events) */
  int32_t commit_delay_frames;   /* ENDED waits for candidates ending this much later (4) */
  int32_t effort_window_frames;  /* Effort window around each boundary, 0 = terms off (20) */
  int32_t effort_after_frames;   /* frames of that window after a boundary; delays scores (0) */
  int32_t event_capacity;        /* events kept between polls, oldest dropped (64) */
  int32_t scale_frames;          /* frames whose median body scale is kept (30) */
  int32_t confidence_window;     /* recent candidates an ENDED's confidence ranks against (2048) */
  double pruned_speed_threshold; /* body units/s; speed minima below it are boundaries (0.75) */
  double speed_sigma_s;          /* smoothing of that speed, seconds (0.05) */
  double select_threshold;       /* pair score a segment must pass, score units (-0.25) */
  double min_peak_speed;         /* body units/s a limb must reach inside a segment (2) */
  double length_prior_s;         /* the typical motion length of the length term, s (1.5) */
  double max_gap_s;              /* a longer timestamp gap ends the stream (0.5 s) */
  double ranges_per_second;      /* work budget in shifted ranges per second of input (9600: ~80
                                    a push at 120 Hz, ~0.75 ms); 0 = no budget */
} labanseg_stream_options;

/* Fills `out` with the defaults (struct_size included). */
LABANSEG_API labanseg_status labanseg_stream_options_default(labanseg_stream_options* out);

/* labanseg::Limb; MERGED marks an offline segment of both limbs merged ("both"). */
typedef enum labanseg_limb {
  LABANSEG_LIMB_RIGHT_ARM = 0,
  LABANSEG_LIMB_LEFT_ARM = 1,
  LABANSEG_LIMB_RIGHT_LEG = 2,
  LABANSEG_LIMB_LEFT_LEG = 3,
  LABANSEG_LIMB_MERGED = 4
} labanseg_limb;
/* "right_arm", "left_arm", "right_leg", "left_leg", "both"; "" for an unknown value. */
LABANSEG_API const char* labanseg_limb_name(int32_t limb);

/* Effort outputs are factor-major: effort[3 * factor + element]. */
#define LABANSEG_EFFORT_FACTOR_COUNT 4 /* 0 Space, 1 Time, 2 Weight, 3 Flow */
#define LABANSEG_EFFORT_OUTPUT_COUNT 12
/* "space", "time", "weight", "flow"; "" for an unknown factor. */
LABANSEG_API const char* labanseg_effort_factor_name(int32_t factor);
/* Element 0 "indirect"/"sustained"/"light"/"free", 1 "neutral", 2 "direct"/"sudden"/"strong"/
 * "bound"; "" when out of range. */
LABANSEG_API const char* labanseg_effort_element_name(int32_t factor, int32_t element);

/* What an event says of its motion (labanseg::SegmentEventKind). Every motion id gets one
 * STARTED, then exactly one ENDED or CANCELLED:
 *   STARTED    provisional: a limb's speed shows a motion began; span = [the boundary it left
 *              from, the frame its speed showed it]. Show a cue, do not commit gameplay to it.
 *   ENDED      final: the committed span and its Effort, confidence, score (never revised).
 *   CANCELLED  retracts the STARTED of the same motion id (span = the started's).
 * An ENDED the early start did not see comes right after its own STARTED. */
typedef enum labanseg_event_kind {
  LABANSEG_EVENT_STARTED = 0,
  LABANSEG_EVENT_ENDED = 1,
  LABANSEG_EVENT_CANCELLED = 2
} labanseg_event_kind;
/* "started", "ended", "cancelled"; "" for an unknown value. */
LABANSEG_API const char* labanseg_event_kind_name(int32_t kind);

/* Which decoder an event comes from (labanseg::SegmentStream). */
typedef enum labanseg_event_stream {
  LABANSEG_STREAM_LIMB = 0, /* each limb decoded alone: one limb's motions never overlap */
  LABANSEG_STREAM_BODY = 1  /* all limbs decoded together, as offline `labanseg segment`: no two
                               body motions overlap, whatever their limbs */
} labanseg_event_stream;

/* One decision about a motion: labanseg::SegmentEvent (segment_event.h) field for field (in an
 * order without hidden padding). No NaN. Effort, element, confidence, score and deviation are
 * filled for ENDED only (zeros otherwise). */
typedef struct labanseg_event {
  uint32_t id;           /* 1, 2, 3 ... per stream, in the order events were queued */
  uint32_t motion;       /* 1, 2, 3 ... per stream: a STARTED and its ENDED/CANCELLED share it */
  int32_t kind;          /* labanseg_event_kind */
  int32_t stream;        /* labanseg_event_stream */
  int32_t limb;          /* labanseg_limb: the limb it ran on (body: the chosen candidate's) */
  int32_t label;         /* a motion-type label once a classifier is set; -1: none */
  double start_s, end_s; /* inclusive bounds, seconds on the caller's clock */
  double confirmed_s;    /* timestamp of the push (or finish) that decided it */
  double latency_s;      /* confirmed_s - end_s */
  int64_t start_frame30, end_frame30;           /* 30 Hz frames from the first accepted push */
  int64_t start_native_frame, end_native_frame; /* native frames from the first accepted push */
  float effort[LABANSEG_EFFORT_OUTPUT_COUNT];   /* each in [0, 1], factor-major */
  float confidence; /* share of recent candidate segments this one outscores, [0, 1] */
  float score;      /* pair score minus select_threshold (> 0 for a kept segment) */
  float deviation;  /* D(start, end) of the shift ensemble */
  int8_t element[LABANSEG_EFFORT_FACTOR_COUNT]; /* winning element (0, 1, 2) per factor */
} labanseg_event;

/* Counters of what push() met (labanseg::StreamStats), since creation or reset. */
typedef struct labanseg_stream_stats {
  uint64_t frames_pushed, frames_accepted, frames30;
  uint64_t wrong_size_frames, nonfinite_timestamps, invalid_frames, frames_before_first_valid;
  uint64_t repeated_timestamps, out_of_order_timestamps, dropped_frames, stream_restarts;
  uint64_t candidates_evaluated, candidates_skipped;
  uint64_t candidates_queued_max; /* most candidates waiting at once (ranges_per_second) */
  uint64_t catch_ups;             /* boundaries finished past the budget: the queue fell behind */
  uint64_t events_confirmed, events_dropped, events_suppressed;
  uint64_t motions_started, motions_ended, motions_cancelled; /* both streams summed */
  uint64_t decoder_forgotten_frames; /* decoder floors moved by its capacity */
} labanseg_stream_stats;

/* A stream for one character of `skeleton`, evaluating `model`. `options` NULL = defaults.
 * MISSING_ROLE (naming the roles) when a required role, or a leg role with limbs = 4, is not
 * mapped; VERSION_MISMATCH for a model of another feature bank; INVALID_ARGUMENT for options out
 * of range. Allocates every buffer the stream needs (a few MiB). */
LABANSEG_API labanseg_status labanseg_stream_create(labanseg_model model,
                                                    labanseg_skeleton skeleton,
                                                    const labanseg_stream_options* options,
                                                    labanseg_stream* out);
/* Feeds one frame: `joint_xyz` holds `float_count` = joint_count x 3 floats (x, y, z of each
 * joint, in the skeleton's order, world space, Y up), `timestamp_s` its time (increasing).
 * INVALID_ARGUMENT (counted in the stats) for a NULL or wrong-sized array or a non-finite time;
 * odd frames (NaN joints, repeated or out-of-order times, gaps) are handled and counted as the
 * runtime documents, returning OK. No allocation. */
LABANSEG_API labanseg_status labanseg_stream_push(labanseg_stream stream, const float* joint_xyz,
                                                  size_t float_count, double timestamp_s);
/* Moves up to `capacity` queued events, oldest first, into `events`; `out_count` gets how
 * many (0 when none). `event_size` must be sizeof(labanseg_event). No allocation. */
LABANSEG_API labanseg_status labanseg_stream_poll(labanseg_stream stream, labanseg_event* events,
                                                  size_t capacity, size_t event_size,
                                                  size_t* out_count);
/* The character left or the take ended: confirms what the end of the data allows (poll after).
 * The next push starts a new stream with the same body scale. */
LABANSEG_API labanseg_status labanseg_stream_finish(labanseg_stream stream);
/* Forgets the stream's data, body scale, queued events and stats. */
LABANSEG_API labanseg_status labanseg_stream_reset(labanseg_stream stream);
/* `stats_size` must be sizeof(labanseg_stream_stats). */
LABANSEG_API labanseg_status labanseg_stream_stats_get(labanseg_stream stream,
                                                       labanseg_stream_stats* out,
                                                       size_t stats_size);
/* The fixed part of an ENDED event's latency, seconds: max(Rs + 2, s + 2 + effort_after_frames)
 * + commit_delay_frames 30 Hz frames after the motion's end (Rs the speed smoothing radius, s the
 * model's max shift), plus up to one input frame: 11 frames (0.37 s) at the defaults with the
 * shipped model (7 frames of feature lag + 4 of commit delay). */
LABANSEG_API labanseg_status labanseg_stream_minimum_latency_s(labanseg_stream stream, double* out);
LABANSEG_API labanseg_status labanseg_stream_free(labanseg_stream stream);

/* [SECTION] Offline segmentation (tools) -------------------------------------------------- */

typedef struct labanseg_offline_options {
  uint32_t struct_size; /* sizeof(labanseg_offline_options) */
  int32_t threads;      /* worker threads, 1..256 (0 = 1) */
  const char* method;   /* NULL or "" = "lma" (the default); any `labanseg segment --method` */
  /* NULL or "name=value,name=value": overrides of the method's parameters, as
   * `labanseg segment --params` takes them (e.g. "sigma_frames=3,limbs=4"). */
  const char* params;
} labanseg_offline_options;

/* One offline segment (the CLI's segments JSON, one entry). */
typedef struct labanseg_segment {
  int32_t limb;       /* labanseg_limb; LABANSEG_LIMB_MERGED when limbs were merged */
  int32_t has_effort; /* 1 when `effort` holds the Effort outputs (LMA methods) */
  int64_t start_frame30, end_frame30;           /* inclusive, 30 Hz frames of the take */
  int64_t start_native_frame, end_native_frame; /* inclusive, 0-based native frames */
  double start_s, end_s;                        /* seconds from the take's first frame */
  double confidence;                            /* [0, 1], higher = more sure */
  float effort[LABANSEG_EFFORT_OUTPUT_COUNT];   /* factor-major, each in [0, 1] */
} labanseg_segment;

/* Segments a whole take of `frame_count` frames, uniformly spaced at the skeleton's native_fps:
 * `joint_xyz` holds `float_count` = frame_count x joint_count x 3 floats, frame-major (world
 * positions as for push). Runs `options->method` ("lma": the model is required; other methods
 * ignore it and accept a null model handle) exactly as `labanseg segment` does on a file with
 * those positions, and stores the segments, ordered by start, in a new segmentation object.
 * INVALID_ARGUMENT for sizes that do not match, fewer than 20 frames at 30 Hz, an unknown method
 * or parameter, non-finite positions; MISSING_ROLE as for streams. Allocates; takes time
 * (tens of milliseconds for a minute of motion). */
LABANSEG_API labanseg_status labanseg_segment_take(labanseg_model model, labanseg_skeleton skeleton,
                                                   const float* joint_xyz, size_t float_count,
                                                   size_t frame_count,
                                                   const labanseg_offline_options* options,
                                                   labanseg_segmentation* out);
LABANSEG_API labanseg_status labanseg_segmentation_count(labanseg_segmentation segmentation,
                                                         size_t* out_count);
/* Copies segments [first, first + count) into `out`; `segment_size` must be
 * sizeof(labanseg_segment). INVALID_ARGUMENT when the range passes the end. */
LABANSEG_API labanseg_status labanseg_segmentation_get(labanseg_segmentation segmentation,
                                                       size_t first, size_t count,
                                                       labanseg_segment* out, size_t segment_size);
LABANSEG_API labanseg_status labanseg_segmentation_free(labanseg_segmentation segmentation);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LABANSEG_LABANSEG_H */
