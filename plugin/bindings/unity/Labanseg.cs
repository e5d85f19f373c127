// Labanseg.cs — the Unity (C#) binding of liblabanseg: an Effort model, a skeleton and one
// stream per character as IDisposable classes over LabansegNative.cs (the C ABI, labanseg.h).
// Guide, install and cost: docs/engines/unity/README.md.
//
//   var model = LabansegModel.Load(Path.Combine(Application.streamingAssetsPath, "effort.lsm"));
//   var skeleton = new LabansegSkeleton(boneNames, parents, 1.0 / Time.fixedDeltaTime);
//   var stream = new LabansegStream(model, skeleton);
//   var events = new SegmentEvent[16];                // reused: polling allocates nothing
//   void FixedUpdate() {
//     for (int j = 0; j < bones.Length; ++j) { var p = bones[j].position; xyz[3*j] = p.x; ... }
//     stream.Push(xyz, Time.fixedTimeAsDouble);
//     int n;
//     do {
//       n = stream.Poll(events);
//       for (int i = 0; i < n; ++i)
//         if (events[i].Stream == EventStream.Body && events[i].Kind == EventKind.Ended)
//           OnMotion(events[i]);                       // final span, Effort, Confidence
//     } while (n == events.Length);
//   }
//   void OnDestroy() { stream.Dispose(); skeleton.Dispose(); model.Dispose(); }
//
// What game code sees: each motion (e.Motion) gets a Started (provisional: a cue at most), then
// exactly one Ended (final span, Effort, Confidence; never revised) or Cancelled (retracts the
// Started). Act on Ended events of the Body stream (no two overlap, as offline `labanseg
// segment`), or of the Limb stream for per-limb reactions. An Ended comes about 0.33 s after the
// motion ends at the defaults (MinimumLatencyS gives the fixed part).
//
// Unity is left-handed, Y up; the method only needs Y up and consistent units (it normalises the
// body scale and mirrors the left arm itself), so world positions can be passed as they are.
//
// Failures throw LabansegException with the library's message: a missing or corrupt model, a
// skeleton without the roles the method needs, a wrong-sized push, an object used after Dispose
// (its handle is kept, so the library says it was freed). Nothing here can make the library read
// past a C# array: every array goes with its own length. Objects not disposed are freed by their
// finalizer (labanseg calls are allowed from any thread); a stream keeps its model and skeleton
// alive inside the library, so they may be disposed first.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;

namespace Labanseg
{
    // A labanseg handle owned by a C# object: freed once, by Dispose or the finalizer.
    public abstract class LabansegObject : IDisposable
    {
        internal Handle handle;  // kept after Dispose: the library then reports "freed" for it
        bool released;

        internal LabansegObject() { }  // the three kinds below only

        // The library's handle, for LabansegNative calls the wrappers do not make.
        public Handle NativeHandle { get { return handle; } }

        // Frees this kind of handle (labanseg_*_free).
        protected abstract Status Free(Handle freed);

        public void Dispose()
        {
            Release();
            GC.SuppressFinalize(this);
        }

        ~LabansegObject() { Release(); }

        void Release()
        {
            if (released || handle.Id == 0) return;  // Id 0: the constructor threw before creating it
            released = true;
            Free(handle);  // cannot fail: a handle this object created, freed once
        }
    }

    // A trained Effort model (the LSEFFORT file `labanseg train` writes; assets/models/effort.lsm).
    public sealed class LabansegModel : LabansegObject
    {
        LabansegModel() { }

        // Checks the library (CheckLayout) and reads the model. Throws LabansegException: Io when
        // the file cannot be read, CorruptData, VersionMismatch.
        public static LabansegModel Load(string path)
        {
            if (path == null) throw new ArgumentNullException("path");
            LabansegNative.CheckLayout();
            var model = new LabansegModel();
            LabansegNative.Check(LabansegNative.labanseg_model_load_file(LabansegNative.Utf8Z(path), out model.handle));
            return model;
        }

        // The same from the file's bytes (e.g. a TextAsset's bytes); they are copied.
        public static LabansegModel Load(byte[] bytes)
        {
            if (bytes == null) throw new ArgumentNullException("bytes");
            LabansegNative.CheckLayout();
            var model = new LabansegModel();
            LabansegNative.Check(LabansegNative.labanseg_model_load_memory(bytes, (UIntPtr)bytes.Length, out model.handle));
            return model;
        }

        protected override Status Free(Handle freed) { return LabansegNative.labanseg_model_free(freed); }
    }

    // A skeleton: joint names in the order positions are pushed, roles detected from the names
    // (CMU, BVH/Mixamo `ns:` prefixes, Plug-in Gait markers; labanseg.h says which).
    public sealed class LabansegSkeleton : LabansegObject
    {
        public readonly int JointCount;

        // parents: jointNames.Length parent indices (-1 = root) or null; nativeFps: the input's
        // nominal rate, Hz. Throws LabansegException (InvalidArgument) for a bad name or parent.
        public LabansegSkeleton(string[] jointNames, int[] parents, double nativeFps)
            : this(jointNames, parents, nativeFps, null) { }

        // roles: what it maps wins over detection (e.g. from Animator.GetBoneTransform); null =
        // detect every role from the names. InvalidArgument for a role naming a joint out of range.
        public LabansegSkeleton(string[] jointNames, int[] parents, double nativeFps, RoleMap roles)
        {
            if (jointNames == null) throw new ArgumentNullException("jointNames");
            if (parents != null && parents.Length != jointNames.Length)  // the ABI cannot see it
                throw new ArgumentException("parents holds " + parents.Length + " entries, jointNames " +
                    jointNames.Length, "parents");
            JointCount = jointNames.Length;
            int[] offsets;
            byte[] text = JoinedUtf8(jointNames, out offsets);
            using (var pinnedText = new Pinned(text))
            {
                var names = new IntPtr[jointNames.Length];
                for (int j = 0; j < names.Length; ++j)  // a null name stays NULL: the library says so
                    names[j] = offsets[j] < 0 ? IntPtr.Zero : pinnedText.Address + offsets[j];
                using (var pinnedNames = new Pinned(names))
                using (var pinnedParents = new Pinned(parents))
                using (var pinnedRoles = new Pinned(roles == null ? null : roles.values))
                {
                    var desc = new SkeletonDesc
                    {
                        StructSize = LabansegNative.SkeletonDescSize, JointCount = jointNames.Length,
                        JointNames = pinnedNames.Address, Parents = pinnedParents.Address,
                        NativeFps = nativeFps, Roles = pinnedRoles.Address
                    };
                    LabansegNative.Check(LabansegNative.labanseg_skeleton_create(ref desc, out handle));
                }
            }
        }

        // The role map in use (explicit and detected): read it back to see what a MissingRole
        // error will name before creating a stream.
        public RoleMap Roles
        {
            get
            {
                var roles = new RoleMap();
                using (var pinned = new Pinned(roles.values))
                    LabansegNative.Check(LabansegNative.labanseg_skeleton_roles(NativeHandle, pinned.Address));
                return roles;
            }
        }

        protected override Status Free(Handle freed) { return LabansegNative.labanseg_skeleton_free(freed); }

        // The names as consecutive NUL-terminated UTF-8 strings; offsets[j] where name j starts
        // (-1 for a null name).
        static byte[] JoinedUtf8(string[] names, out int[] offsets)
        {
            var bytes = new List<byte>();
            offsets = new int[names.Length];
            for (int j = 0; j < names.Length; ++j)
            {
                offsets[j] = names[j] == null ? -1 : bytes.Count;
                if (names[j] != null) bytes.AddRange(LabansegNative.Utf8Z(names[j]));
            }
            return bytes.ToArray();
        }
    }

    // Which joints feed each role (labanseg_role_map): up to MaxJointsPerRole joint indices per
    // role, averaged (markers around a joint); a role with none is unmapped.
    public sealed class RoleMap
    {
        const int Slots = LabansegNative.MaxJointsPerRole;
        const int CountsAt = LabansegNative.RoleCount * Slots;

        // labanseg_role_map as its int32s: joint[RoleCount][Slots] (unused = -1), then count[RoleCount].
        internal readonly int[] values = new int[CountsAt + LabansegNative.RoleCount];

        public RoleMap()
        {
            for (int i = 0; i < CountsAt; ++i) values[i] = -1;
        }

        // Maps `role` to `joints` (indices in the skeleton's order; none = unmapped).
        public void Set(Role role, params int[] joints)
        {
            int r = RoleIndex(role);
            if (joints == null) joints = new int[0];
            if (joints.Length > Slots)
                throw new ArgumentException(role + ": " + joints.Length + " joints, at most " + Slots, "joints");
            for (int k = 0; k < Slots; ++k) values[r * Slots + k] = k < joints.Length ? joints[k] : -1;
            values[CountsAt + r] = joints.Length;
        }

        // The joints mapped to `role` (empty when unmapped).
        public int[] Joints(Role role)
        {
            int r = RoleIndex(role);
            var joints = new int[Math.Max(0, Math.Min(Slots, values[CountsAt + r]))];
            Array.Copy(values, r * Slots, joints, 0, joints.Length);
            return joints;
        }

        public bool IsMapped(Role role) { return values[CountsAt + RoleIndex(role)] > 0; }

        // "sternum", "left_wrist", ... (the library's names, as role-map files use them).
        public static string Name(Role role) { return LabansegNative.FromUtf8(LabansegNative.labanseg_role_name((int)role)); }

        static int RoleIndex(Role role)
        {
            if ((int)role < 0 || (int)role >= LabansegNative.RoleCount)
                throw LabansegNative.OutOfRange("role", (int)role, LabansegNative.RoleCount);
            return (int)role;
        }
    }

    // One character's live stream: Push every tick, Poll the decided events.
    public sealed class LabansegStream : LabansegObject
    {
        public LabansegStream(LabansegModel model, LabansegSkeleton skeleton)
            : this(model, skeleton, StreamOptions.Default()) { }

        // options: start from StreamOptions.Default() (a StructSize other than its own is refused).
        // Throws LabansegException: MissingRole naming the roles the skeleton lacks,
        // InvalidArgument for options out of range.
        public LabansegStream(LabansegModel model, LabansegSkeleton skeleton, StreamOptions options)
        {
            if (model == null) throw new ArgumentNullException("model");
            if (skeleton == null) throw new ArgumentNullException("skeleton");
            LabansegNative.Check(LabansegNative.labanseg_stream_create(model.NativeHandle, skeleton.NativeHandle, ref options,
                out handle));
        }

        // xyz: JointCount x 3 world positions (x, y, z per joint, in the skeleton's order, Y up);
        // timestampS: seconds, increasing. Odd frames (NaN joints, repeated times, gaps) are
        // counted in Stats, not errors; a wrong-sized or null array is. No allocation.
        public void Push(float[] xyz, double timestampS)
        {
            UIntPtr count = (UIntPtr)(xyz == null ? 0 : xyz.Length);
            LabansegNative.Check(LabansegNative.labanseg_stream_push(NativeHandle, xyz, count, timestampS));
        }

        // Moves up to events.Length queued events, oldest first, into events[0, n) and returns n
        // (0 when none); poll again while it returns events.Length. No allocation.
        public int Poll(SegmentEvent[] events)
        {
            if (events == null) throw new ArgumentNullException("events");
            UIntPtr count;
            using (var pinned = new Pinned(events))
                LabansegNative.Check(LabansegNative.labanseg_stream_poll(NativeHandle, pinned.Address,
                    (UIntPtr)events.Length, (UIntPtr)LabansegNative.EventSize, out count));
            return (int)count;
        }

        // The character left or the take ended: confirms what the end of the data allows (poll
        // after). The next Push starts a new stream with the same body scale.
        public void Finish() { LabansegNative.Check(LabansegNative.labanseg_stream_finish(NativeHandle)); }

        // Forgets the data, body scale, queued events and stats.
        public void Reset() { LabansegNative.Check(LabansegNative.labanseg_stream_reset(NativeHandle)); }

        public StreamStats Stats
        {
            get
            {
                StreamStats stats;
                LabansegNative.Check(LabansegNative.labanseg_stream_stats_get(NativeHandle, out stats,
                    (UIntPtr)LabansegNative.StreamStatsSize));
                return stats;
            }
        }

        // The fixed part of an Ended event's latency after the motion's end, seconds.
        public double MinimumLatencyS
        {
            get
            {
                double seconds;
                LabansegNative.Check(LabansegNative.labanseg_stream_minimum_latency_s(NativeHandle, out seconds));
                return seconds;
            }
        }

        protected override Status Free(Handle freed) { return LabansegNative.labanseg_stream_free(freed); }
    }

    // Whole takes at once, for editor tools: the segments `labanseg segment` gives.
    public static class LabansegOffline
    {
        // xyz: frameCount x JointCount x 3 world positions, frame-major, uniformly spaced at the
        // skeleton's nativeFps. method: null for "lma" (needs the model; other methods accept
        // null); parameters: null or "name=value,...". Segments ordered by start. Allocates;
        // tens of milliseconds for a minute of motion.
        public static Segment[] SegmentTake(LabansegModel model, LabansegSkeleton skeleton, float[] xyz,
            int frameCount, string method = null, string parameters = null)
        {
            if (skeleton == null) throw new ArgumentNullException("skeleton");
            Handle segmentation;
            using (var pinnedMethod = new Pinned(LabansegNative.Utf8Z(method)))
            using (var pinnedParams = new Pinned(LabansegNative.Utf8Z(parameters)))
            {
                var options = new OfflineOptions
                {
                    StructSize = LabansegNative.OfflineOptionsSize, Threads = 1,
                    Method = pinnedMethod.Address, Params = pinnedParams.Address
                };
                UIntPtr floats = (UIntPtr)(xyz == null ? 0 : xyz.Length);
                LabansegNative.Check(LabansegNative.labanseg_segment_take(model == null ? default(Handle) : model.NativeHandle,
                    skeleton.NativeHandle, xyz, floats, (UIntPtr)frameCount, ref options, out segmentation));
            }
            try
            {
                UIntPtr count;
                LabansegNative.Check(LabansegNative.labanseg_segmentation_count(segmentation, out count));
                var segments = new Segment[(int)count];
                LabansegNative.Check(LabansegNative.labanseg_segmentation_get(segmentation, UIntPtr.Zero, count,
                    segments, (UIntPtr)LabansegNative.SegmentSize));
                return segments;
            }
            finally
            {
                LabansegNative.labanseg_segmentation_free(segmentation);
            }
        }
    }

    // An array pinned for the length of a native call (null pins nothing: Address is IntPtr.Zero).
    struct Pinned : IDisposable
    {
        GCHandle handle;

        public Pinned(Array array)
        {
            handle = array == null ? default(GCHandle) : GCHandle.Alloc(array, GCHandleType.Pinned);
        }

        public IntPtr Address { get { return handle.IsAllocated ? handle.AddrOfPinnedObject() : IntPtr.Zero; } }

        public void Dispose()
        {
            if (handle.IsAllocated) handle.Free();
        }
    }
}
