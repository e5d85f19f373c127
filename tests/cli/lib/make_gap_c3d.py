# Writes a longer copy of a float-storage Intel C3D take (no analog data) with one long gap, for
# tests/cli/segment_gaps_cli.sh: the frames are played forward and back (ping-pong) to TOTAL
# frames, and every marker of frames [GAP_FIRST, GAP_LAST] (0-based) is marked missing
# (residual -1, as capture software marks an occluded marker). Usage:
#   python3 make_gap_c3d.py IN.c3d OUT.c3d TOTAL GAP_FIRST GAP_LAST
import struct, sys
src, dst, total, g0, g1 = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
data = bytearray(open(src, "rb").read())
pblock = data[0]
p = (pblock - 1) * 512
assert data[p + 3] == 84, "Intel processor expected"
points, analog, first, last = struct.unpack_from("<4h", data, 2)
scale = struct.unpack_from("<f", data, 12)[0]
start_block = struct.unpack_from("<h", data, 16)[0]
assert scale < 0 and analog == 0, "float storage without analog data expected"
# Walk the parameters: TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD override the header frames.
groups, params = {}, {}
q = p + 4
while True:
    nlen = struct.unpack_from("b", data, q)[0]
    gid = struct.unpack_from("b", data, q + 1)[0]
    if nlen == 0:
        break
    name = bytes(data[q + 2:q + 2 + abs(nlen)]).decode("ascii", "replace").upper()
    at = q + 2 + abs(nlen)
    step = struct.unpack_from("<h", data, at)[0]
    if gid < 0:
        groups[-gid] = name
    else:
        params[(gid, name)] = at + 2  # type byte here
    if step == 0:
        break
    q = at + step
frame_size = points * 16
body = data[(start_block - 1) * 512:]
n = last - first + 1
frames = [body[f * frame_size:(f + 1) * frame_size] for f in range(n)]
order = []
while len(order) < total:
    order += list(range(n)) + list(range(n - 2, 0, -1))
order = order[:total]
out = bytearray()
for k, f in enumerate(order):
    fr = bytearray(frames[f])
    if g0 <= k <= g1:
        for m in range(points):
            struct.pack_into("<f", fr, m * 16 + 12, -1.0)
    out += fr
head = bytearray(data[:(start_block - 1) * 512])
struct.pack_into("<h", head, 8, first + total - 1)
for (gid, name), at in params.items():
    if groups.get(gid) == "TRIAL" and name in ("ACTUAL_START_FIELD", "ACTUAL_END_FIELD"):
        value = first if name == "ACTUAL_START_FIELD" else first + total - 1
        typ, dims = struct.unpack_from("<bB", head, at)
        struct.pack_into("<HH", head, at + 2 + dims, value & 0xFFFF, value >> 16)
    if groups.get(gid) == "POINT" and name == "FRAMES":
        typ, dims = struct.unpack_from("<bB", head, at)
        struct.pack_into("<H", head, at + 2 + dims, min(total, 65535))
out = head + out
out += b"\0" * ((-len(out)) % 512)
open(dst, "wb").write(out)
