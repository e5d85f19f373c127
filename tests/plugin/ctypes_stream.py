#!/usr/bin/env python3
"""ctypes_stream: liblabanseg from Python through ctypes, as an engine's foreign-function layer
binds it (no labanseg Python package, no compiled glue).

    python3 ctypes_stream.py LIBLABANSEG.so MODEL PREFIX

PREFIX.positions and PREFIX.events come from plugin_reference (tests/plugin): the take's joint
world positions and the C++ runtime's events for them. The script checks the ABI version,
describes the skeleton, reads the role map back, streams every frame (t = frame / fps, a poll
after each push, finish at the end), prints each ended event of the body stream (what a game
acts on), and checks that the events equal the C++ runtime's and that every motion id gets one
started, then one ended or cancelled; it also checks that a wrong-sized push and a freed handle
give error codes and one-line messages. A missing PREFIX.positions (no shared data) prints SKIPPED and exits 0,
or 1 under LABANSEG_REQUIRE_DATA=1. Exit code 0 when everything holds.
"""
import array
import ctypes as C
import os
import struct
import sys

ABI_VERSION = 2
OK, INVALID_ARGUMENT, INVALID_HANDLE = 0, 1, 2
STARTED, ENDED, CANCELLED = 0, 1, 2  # labanseg_event_kind
STREAM_LIMB, STREAM_BODY = 0, 1      # labanseg_event_stream
ROLE_COUNT, REQUIRED_ROLES, JOINTS_PER_ROLE = 15, 9, 4


# Mirrors of labanseg.h (field order and types exactly as declared there).
class Handle(C.Structure):
    _fields_ = [("id", C.c_uint64)]


class RoleMap(C.Structure):
    _fields_ = [("joint", (C.c_int32 * JOINTS_PER_ROLE) * ROLE_COUNT), ("count", C.c_int32 * ROLE_COUNT)]


class SkeletonDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("joint_count", C.c_int32),
                ("joint_names", C.POINTER(C.c_char_p)), ("parents", C.POINTER(C.c_int32)),
                ("native_fps", C.c_double), ("roles", C.POINTER(RoleMap))]


class Event(C.Structure):
    _fields_ = [("id", C.c_uint32), ("motion", C.c_uint32), ("kind", C.c_int32),
                ("stream", C.c_int32), ("limb", C.c_int32), ("label", C.c_int32),
                ("start_s", C.c_double), ("end_s", C.c_double),
                ("confirmed_s", C.c_double), ("latency_s", C.c_double),
                ("start_frame30", C.c_int64), ("end_frame30", C.c_int64),
                ("start_native_frame", C.c_int64), ("end_native_frame", C.c_int64),
                ("effort", C.c_float * 12), ("confidence", C.c_float), ("score", C.c_float),
                ("deviation", C.c_float), ("element", C.c_int8 * 4)]


def bind(path):
    lib = C.CDLL(path)
    status = C.c_int
    sig = {
        "labanseg_abi_version": (C.c_uint32, []),
        "labanseg_last_error_message": (C.c_char_p, []),
        "labanseg_limb_name": (C.c_char_p, [C.c_int32]),
        "labanseg_event_kind_name": (C.c_char_p, [C.c_int32]),
        "labanseg_role_name": (C.c_char_p, [C.c_int32]),
        "labanseg_effort_element_name": (C.c_char_p, [C.c_int32, C.c_int32]),
        "labanseg_model_load_file": (status, [C.c_char_p, C.POINTER(Handle)]),
        "labanseg_model_free": (status, [Handle]),
        "labanseg_skeleton_create": (status, [C.POINTER(SkeletonDesc), C.POINTER(Handle)]),
        "labanseg_skeleton_roles": (status, [Handle, C.POINTER(RoleMap)]),
        "labanseg_skeleton_free": (status, [Handle]),
        "labanseg_stream_create": (status, [Handle, Handle, C.c_void_p, C.POINTER(Handle)]),
        "labanseg_stream_push": (status, [Handle, C.POINTER(C.c_float), C.c_size_t, C.c_double]),
        "labanseg_stream_poll": (status, [Handle, C.POINTER(Event), C.c_size_t, C.c_size_t,
                                          C.POINTER(C.c_size_t)]),
        "labanseg_stream_finish": (status, [Handle]),
        "labanseg_stream_free": (status, [Handle]),
    }
    for name, (restype, argtypes) in sig.items():
        fn = getattr(lib, name)
        fn.restype, fn.argtypes = restype, argtypes
    return lib


def read_positions(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"LSPOS001":
        raise ValueError(path + ": not a positions file")
    joints, frames, fps = struct.unpack_from("<IId", data, 8)
    at = 24
    names, parents = [], []
    for _ in range(joints):
        (n,) = struct.unpack_from("<I", data, at)
        names.append(data[at + 4:at + 4 + n])
        (p,) = struct.unpack_from("<i", data, at + 4 + n)
        parents.append(p)
        at += 8 + n
    xyz = array.array("f")
    xyz.frombytes(data[at:at + frames * joints * 3 * 4])
    return names, parents, fps, frames, xyz


def read_events(path):
    events = []
    with open(path) as f:
        for line in f:
            v = line.split()
            # plugin_reference's print_event order, as as_tuple() below.
            events.append((*map(int, v[0:6]), *map(float, v[6:10]), *map(int, v[10:14]),
                           *map(float, v[14:29]), *map(int, v[29:33])))
    return events


def as_tuple(e):
    # Floats widen to Python floats exactly, as the reference file's %.17g of the widened value.
    return (e.id, e.motion, e.kind, e.stream, e.limb, e.label, e.start_s, e.end_s, e.confirmed_s,
            e.latency_s, e.start_frame30, e.end_frame30, e.start_native_frame, e.end_native_frame,
            *e.effort, e.confidence, e.score, e.deviation, *e.element)


def motion_failures(events):
    """Every motion id: one STARTED first, then exactly one ENDED or CANCELLED of its stream."""
    seen = {}  # motion -> [stream, closed]
    failures = []
    for e in events:
        if e.kind == STARTED:
            if e.motion in seen:
                failures.append("motion %d started twice" % e.motion)
            seen[e.motion] = [e.stream, 0]
        elif e.motion not in seen:
            failures.append("motion %d: kind %d before its start" % (e.motion, e.kind))
        else:
            m = seen[e.motion]
            if m[1] or m[0] != e.stream:
                failures.append("motion %d closed twice or on another stream" % e.motion)
            m[1] += 1
    failures += ["motion %d never ended nor cancelled" % k for k, m in seen.items() if m[1] != 1]
    if sorted(seen) != list(range(1, len(seen) + 1)):
        failures.append("motion ids are not 1..%d" % len(seen))
    return failures


def main():
    if len(sys.argv) != 4:
        print("usage: ctypes_stream.py LIBLABANSEG MODEL PREFIX", file=sys.stderr)
        return 2
    lib_path, model_path, prefix = sys.argv[1:]
    if not os.path.exists(prefix + ".positions"):
        if os.environ.get("LABANSEG_REQUIRE_DATA") == "1":
            print("FAIL: %s.positions missing (shared data required)" % prefix, file=sys.stderr)
            return 1
        print("SKIPPED (no positions at %s.positions: shared data missing)" % prefix)
        return 0
    lib = bind(lib_path)
    failures = []

    def check(status, what):
        if status != OK:
            raise RuntimeError("%s: %s" % (what, lib.labanseg_last_error_message().decode()))

    if lib.labanseg_abi_version() != ABI_VERSION:
        print("FAIL: library ABI %d, script written for %d" % (lib.labanseg_abi_version(), ABI_VERSION))
        return 1
    names, parents, fps, frames, xyz = read_positions(prefix + ".positions")
    joints = len(names)

    model = Handle()
    check(lib.labanseg_model_load_file(model_path.encode(), C.byref(model)), "load model")
    c_names = (C.c_char_p * joints)(*names)
    c_parents = (C.c_int32 * joints)(*parents)
    desc = SkeletonDesc(C.sizeof(SkeletonDesc), joints, c_names, c_parents, fps, None)
    skeleton = Handle()
    check(lib.labanseg_skeleton_create(C.byref(desc), C.byref(skeleton)), "skeleton")
    roles = RoleMap()
    check(lib.labanseg_skeleton_roles(skeleton, C.byref(roles)), "roles")
    mapped = ["%s=%s" % (lib.labanseg_role_name(r).decode(), names[roles.joint[r][0]].decode())
              for r in range(ROLE_COUNT) if roles.count[r] > 0]
    print("%d joints, %d frames at %g Hz; roles: %s" % (joints, frames, fps, " ".join(mapped)))
    if any(roles.count[r] == 0 for r in range(REQUIRED_ROLES)):
        failures.append("a required role is unmapped")

    stream = Handle()
    check(lib.labanseg_stream_create(model, skeleton, None, C.byref(stream)), "stream")
    floats = (C.c_float * len(xyz)).from_buffer(xyz)
    per_frame = joints * 3
    events = (Event * 16)()
    count = C.c_size_t()
    got, polled = [], []

    def poll():
        check(lib.labanseg_stream_poll(stream, events, 16, C.sizeof(Event), C.byref(count)), "poll")
        for e in events[:count.value]:
            # What a game acts on: the body stream's ended events (final span and Effort).
            if e.stream == STREAM_BODY and e.kind == ENDED:
                words = " ".join(lib.labanseg_effort_element_name(f, e.element[f]).decode()
                                 for f in range(4) if e.element[f] != 1) or "neutral"
                print("motion %-3d %-9s %7.2f-%7.2f s  %-28s conf %.2f  latency %.2f s"
                      % (e.motion, lib.labanseg_limb_name(e.limb).decode(), e.start_s, e.end_s,
                         words, e.confidence, e.latency_s))
            got.append(as_tuple(e))
            polled.append(Event.from_buffer_copy(e))
        return count.value

    base = C.addressof(floats)
    for f in range(frames):
        frame_ptr = C.cast(base + 4 * per_frame * f, C.POINTER(C.c_float))
        check(lib.labanseg_stream_push(stream, frame_ptr, per_frame, f / fps), "push")
        poll()
    check(lib.labanseg_stream_finish(stream), "finish")
    while poll() > 0:
        pass

    expected = read_events(prefix + ".events")
    same = sum(1 for a, b in zip(got, expected) if a == b)
    kinds = [sum(1 for e in polled if e.kind == k) for k in (STARTED, ENDED, CANCELLED)]
    body = sum(1 for e in polled if e.kind == ENDED and e.stream == STREAM_BODY)
    print("%d events (%s); %d equal to the C++ runtime's (%d there); %d body motions ended"
          % (len(got), ", ".join("%d %s" % (n, lib.labanseg_event_kind_name(k).decode())
                                 for k, n in enumerate(kinds)), same, len(expected), body))
    if not got or body == 0:
        failures.append("no events or no body ended events")
    failures += motion_failures(polled)
    if same != len(got) or len(got) != len(expected):
        failures.append("events differ from the C++ runtime's")

    # Misuse through the FFI: error codes and one-line messages, no crash.
    status = lib.labanseg_stream_push(stream, floats, per_frame - 1, frames / fps)
    message = lib.labanseg_last_error_message().decode()
    print("wrong-sized push -> %d: %s" % (status, message))
    if status != INVALID_ARGUMENT or "expected %d" % per_frame not in message:
        failures.append("wrong-sized push: %d %r" % (status, message))
    check(lib.labanseg_stream_free(stream), "free")
    status = lib.labanseg_stream_push(stream, floats, per_frame, frames / fps)
    message = lib.labanseg_last_error_message().decode()
    print("push after free -> %d: %s" % (status, message))
    if status != INVALID_HANDLE or "freed" not in message:
        failures.append("push after free: %d %r" % (status, message))

    check(lib.labanseg_skeleton_free(skeleton), "free skeleton")
    check(lib.labanseg_model_free(model), "free model")
    for f in failures:
        print("FAIL: " + f)
    print("ctypes_stream: " + ("OK" if not failures else "FAILED"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
