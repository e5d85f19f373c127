// LabansegNative.cs — liblabanseg's C ABI (plugin/include/labanseg/labanseg.h, ABI 2) as C#
// declares it: the enums, the structs field for field, the P/Invoke entry points and the one
// exception type. Labanseg.cs wraps them in IDisposable classes; call these directly only for
// what the wrappers leave out (see docs/engines/unity/README.md).
//
// Supports: C# 7.0 (Debian's mcs, Mono 6.8) and current Unity (Roslyn, Mono or IL2CPP), either
// API compatibility level (.NET Standard 2.1 or .NET Framework): strings cross as UTF-8 bytes
// converted here, not with the Marshal UTF-8 helpers .NET Framework lacks. No unsafe code.
// Built and run in CTest (plugin_mono_86_01, tests/plugin/cs_stream_test.cs).
//
// Every struct here is blittable (only numbers, enums, IntPtr and nested blittable structs, no
// arrays, strings or bools), so the library writes events straight into a pinned C# array and
// a push and a poll allocate nothing in C#. The sizes are labanseg.h's on 64-bit platforms;
// CheckLayout() verifies them and the ABI version (LabansegModel.Load calls it).
using System;
using System.Runtime.InteropServices;
using System.Text;

namespace Labanseg
{
    // labanseg_status.
    public enum Status : int
    {
        Ok = 0, InvalidArgument = 1, InvalidHandle = 2, MissingRole = 3, CorruptData = 4,
        VersionMismatch = 5, BufferTooSmall = 6, Io = 7, OutOfMemory = 8, Internal = 9
    }

    // labanseg_role: the joints the method reads. Sternum .. RightWrist are required; the legs feed
    // whole-body limbs (StreamOptions.Limbs 0 or 4).
    public enum Role : int
    {
        Sternum = 0, Head, Pelvis, LeftShoulder, LeftElbow, LeftWrist, RightShoulder, RightElbow, RightWrist,
        LeftHip, LeftKnee, LeftAnkle, RightHip, RightKnee, RightAnkle
    }

    public enum Limb : int { RightArm = 0, LeftArm = 1, RightLeg = 2, LeftLeg = 3, Merged = 4 }
    public enum EventKind : int { Started = 0, Ended = 1, Cancelled = 2 }  // labanseg_event_kind
    public enum EventStream : int { Limb = 0, Body = 1 }                   // labanseg_event_stream

    // A failed labanseg call: its status and the library's one-line message, e.g.
    // "labanseg_stream_push: joint_xyz holds 90 floats, expected 93 (31 joints x 3)".
    public sealed class LabansegException : Exception
    {
        public readonly Status Status;
        public LabansegException(Status status, string message) : base(message) { Status = status; }
    }

    // An opaque 64-bit handle (model, skeleton, stream, segmentation); Id 0 is null.
    [StructLayout(LayoutKind.Sequential)] public struct Handle { public ulong Id; }

    [StructLayout(LayoutKind.Sequential)]
    public struct SkeletonDesc  // labanseg_skeleton_desc, 40 bytes
    {
        public uint StructSize;     // Marshal.SizeOf<SkeletonDesc>()
        public int JointCount;
        public IntPtr JointNames;   // const char* const*: JointCount NUL-terminated UTF-8 names
        public IntPtr Parents;      // const int32_t[JointCount] (-1 = root) or IntPtr.Zero
        public double NativeFps;    // the input's nominal rate, Hz
        public IntPtr Roles;        // const labanseg_role_map* or IntPtr.Zero (detect from names)
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct StreamOptions  // labanseg_stream_options, 96 bytes; docs/runtime.md explains each
    {
        public uint StructSize;            // set by Default(); any other value is refused
        public int Limbs;                  // 0 arms and legs when the legs are mapped, else arms; 2; 4
        public int LimbStreams, BodyStream;           // 1/0: per-limb decoders, the body decoder
        public int CommitDelayFrames, EffortWindowFrames, EffortAfterFrames;  // 30 Hz frames
        public int EventCapacity;          // events kept between polls, oldest dropped
        public int ScaleFrames, ConfidenceWindow;
        public double PrunedSpeedThreshold;  // body units/s
        public double SpeedSigmaS;           // seconds
        public double SelectThreshold, MinPeakSpeed, LengthPriorS, MaxGapS;
        public double RangesPerSecond;       // work budget, shifted ranges per second of input; 0 = none

        // The library's defaults, StructSize included.
        public static StreamOptions Default()
        {
            StreamOptions options;
            LabansegNative.Check(LabansegNative.labanseg_stream_options_default(out options));
            return options;
        }
    }

    // The three outputs of one Effort factor's net, each in [0, 1].
    [StructLayout(LayoutKind.Sequential)]
    public struct FactorOutputs
    {
        // Space: indirect, neutral, direct. Time: sustained, neutral, sudden.
        // Weight: light, neutral, strong. Flow: free, neutral, bound.
        public float Indulging, Neutral, Condensing;

        public float this[int element]
        {
            get
            {
                switch (element)
                {
                    case 0: return Indulging;
                    case 1: return Neutral;
                    case 2: return Condensing;
                }
                throw LabansegNative.OutOfRange("element", element, 3);
            }
        }
    }

    // labanseg's effort[12], factor-major (effort[3 * factor + element]).
    [StructLayout(LayoutKind.Sequential)]
    public struct EffortOutputs
    {
        public FactorOutputs Space, Time, Weight, Flow;

        // factor: 0 Space, 1 Time, 2 Weight, 3 Flow.
        public FactorOutputs this[int factor]
        {
            get
            {
                switch (factor)
                {
                    case 0: return Space;
                    case 1: return Time;
                    case 2: return Weight;
                    case 3: return Flow;
                }
                throw LabansegNative.OutOfRange("factor", factor, 4);
            }
        }
    }

    // labanseg_event's element[4]: the winning element per factor, 0 indulging, 1 neutral,
    // 2 condensing (Element[1] == 2 is Sudden).
    [StructLayout(LayoutKind.Sequential)]
    public struct EffortElements
    {
        public sbyte Space, Time, Weight, Flow;

        public int this[int factor]
        {
            get
            {
                switch (factor)
                {
                    case 0: return Space;
                    case 1: return Time;
                    case 2: return Weight;
                    case 3: return Flow;
                }
                throw LabansegNative.OutOfRange("factor", factor, 4);
            }
        }
    }

    // labanseg_event, 152 bytes: one decision about a motion. Every Motion gets one Started
    // (provisional), then exactly one Ended (final) or Cancelled (retracts the Started).
    [StructLayout(LayoutKind.Sequential)]
    public struct SegmentEvent
    {
        public uint Id;                 // 1, 2, 3 ... per stream, in the order events were queued
        public uint Motion;             // a Started and its Ended/Cancelled share it
        public EventKind Kind;
        public EventStream Stream;
        public Limb Limb;               // the limb it ran on (body: the chosen candidate's)
        public int Label;               // motion-type label; -1: none
        public double StartS, EndS;     // inclusive bounds, seconds on the caller's clock
        public double ConfirmedS;       // timestamp of the push (or finish) that decided it
        public double LatencyS;         // ConfirmedS - EndS
        public long StartFrame30, EndFrame30;          // 30 Hz frames from the first accepted push
        public long StartNativeFrame, EndNativeFrame;  // native frames from the first accepted push
        // Ended only (zeros otherwise):
        public EffortOutputs Effort;
        public float Confidence;        // share of recent candidates this one outscores, [0, 1]
        public float Score;             // pair score minus the select threshold (> 0 when kept)
        public float Deviation;         // D(start, end) of the shift ensemble
        public EffortElements Element;
    }

    // labanseg_stream_stats, 176 bytes: what push() met since creation or reset.
    [StructLayout(LayoutKind.Sequential)]
    public struct StreamStats
    {
        public ulong FramesPushed, FramesAccepted, Frames30;
        public ulong WrongSizeFrames, NonfiniteTimestamps, InvalidFrames, FramesBeforeFirstValid;
        public ulong RepeatedTimestamps, OutOfOrderTimestamps, DroppedFrames, StreamRestarts;
        public ulong CandidatesEvaluated, CandidatesSkipped, CandidatesQueuedMax, CatchUps;
        public ulong EventsConfirmed, EventsDropped, EventsSuppressed;
        public ulong MotionsStarted, MotionsEnded, MotionsCancelled;  // both streams summed
        public ulong DecoderForgottenFrames;
    }

    // labanseg_offline_options, 24 bytes.
    [StructLayout(LayoutKind.Sequential)]
    public struct OfflineOptions
    {
        public uint StructSize;
        public int Threads;         // 1..256 (0 = 1)
        public IntPtr Method;       // NUL-terminated UTF-8 or IntPtr.Zero ("lma")
        public IntPtr Params;       // "name=value,..." as `labanseg segment --params`, or IntPtr.Zero
    }

    // labanseg_segment, 112 bytes: one offline segment.
    [StructLayout(LayoutKind.Sequential)]
    public struct Segment
    {
        public Limb Limb;           // Merged when limbs were merged
        public int HasEffort;       // 1 when Effort holds the Effort outputs (LMA methods)
        public long StartFrame30, EndFrame30;          // inclusive, 30 Hz frames of the take
        public long StartNativeFrame, EndNativeFrame;  // inclusive, 0-based native frames
        public double StartS, EndS;                    // seconds from the take's first frame
        public double Confidence;                      // [0, 1]
        public EffortOutputs Effort;
    }

    public static class LabansegNative
    {
        const string Lib = "labanseg";  // liblabanseg.so / labanseg.dll / liblabanseg.dylib
        public const uint AbiVersion = 2;

        // Byte sizes labanseg.h pins (its static_asserts), on 64-bit platforms.
        public const int EventSize = 152, SegmentSize = 112, StreamOptionsSize = 96,
            StreamStatsSize = 176, SkeletonDescSize = 40, OfflineOptionsSize = 24;
        public const int RoleCount = 15, RequiredRoleCount = 9, MaxJointsPerRole = 4;

        [DllImport(Lib)] public static extern uint labanseg_abi_version();
        [DllImport(Lib)] public static extern IntPtr labanseg_version_string();
        [DllImport(Lib)] public static extern Status labanseg_last_error();
        [DllImport(Lib)] public static extern IntPtr labanseg_last_error_message();
        [DllImport(Lib)] public static extern IntPtr labanseg_role_name(int role);
        [DllImport(Lib)] public static extern IntPtr labanseg_limb_name(int limb);
        [DllImport(Lib)] public static extern IntPtr labanseg_event_kind_name(int kind);
        [DllImport(Lib)] public static extern IntPtr labanseg_effort_element_name(int factor, int element);

        // path: NUL-terminated UTF-8 (Utf8Z).
        [DllImport(Lib)] public static extern Status labanseg_model_load_file(byte[] path, out Handle model);
        [DllImport(Lib)] public static extern Status labanseg_model_load_memory(byte[] bytes, UIntPtr size, out Handle model);
        [DllImport(Lib)] public static extern Status labanseg_model_free(Handle model);

        [DllImport(Lib)] public static extern Status labanseg_skeleton_create(ref SkeletonDesc desc, out Handle skeleton);
        // roles: a pinned labanseg_role_map, as RoleMap holds it (int32 joint[15][4], count[15]).
        [DllImport(Lib)] public static extern Status labanseg_skeleton_roles(Handle skeleton, IntPtr roles);
        [DllImport(Lib)] public static extern Status labanseg_skeleton_joint_count(Handle skeleton, out int count);
        [DllImport(Lib)] public static extern Status labanseg_skeleton_free(Handle skeleton);

        [DllImport(Lib)] public static extern Status labanseg_stream_options_default(out StreamOptions options);
        [DllImport(Lib)] public static extern Status labanseg_stream_create(Handle model, Handle skeleton,
            ref StreamOptions options, out Handle stream);
        [DllImport(Lib)] public static extern Status labanseg_stream_push(Handle stream, float[] jointXyz,
            UIntPtr floatCount, double timestampS);
        // events: a pinned SegmentEvent[capacity] (LabansegStream.Poll pins the caller's array). Not
        // declared as [Out] SegmentEvent[]: Mono copies arrays of structs element by element,
        // blittable or not (6.5 us for 16 events, against 0.25 us pinned).
        [DllImport(Lib)] public static extern Status labanseg_stream_poll(Handle stream, IntPtr events,
            UIntPtr capacity, UIntPtr eventSize, out UIntPtr count);
        [DllImport(Lib)] public static extern Status labanseg_stream_finish(Handle stream);
        [DllImport(Lib)] public static extern Status labanseg_stream_reset(Handle stream);
        [DllImport(Lib)] public static extern Status labanseg_stream_stats_get(Handle stream, out StreamStats stats,
            UIntPtr statsSize);
        [DllImport(Lib)] public static extern Status labanseg_stream_minimum_latency_s(Handle stream, out double seconds);
        [DllImport(Lib)] public static extern Status labanseg_stream_free(Handle stream);

        [DllImport(Lib)] public static extern Status labanseg_segment_take(Handle model, Handle skeleton,
            float[] jointXyz, UIntPtr floatCount, UIntPtr frameCount, ref OfflineOptions options,
            out Handle segmentation);
        [DllImport(Lib)] public static extern Status labanseg_segmentation_count(Handle segmentation, out UIntPtr count);
        [DllImport(Lib)] public static extern Status labanseg_segmentation_get(Handle segmentation, UIntPtr first,
            UIntPtr count, [Out] Segment[] segments, UIntPtr segmentSize);
        [DllImport(Lib)] public static extern Status labanseg_segmentation_free(Handle segmentation);

        // This thread's latest failure, as labanseg said it ("" after a success).
        public static string LastError() { return FromUtf8(labanseg_last_error_message()); }

        // Throws a LabansegException with the library's message unless status is Ok. Call it right
        // after the failing call, on the same thread (the message is per thread).
        public static void Check(Status status)
        {
            if (status != Status.Ok) throw new LabansegException(status, LastError() + " (" + status + ")");
        }

        // The library's ABI and this file's struct sizes must be labanseg.h's (ABI 2, 64-bit);
        // throws a LabansegException (VersionMismatch) naming what differs.
        public static void CheckLayout()
        {
            uint abi = labanseg_abi_version();
            if (abi != AbiVersion)
                throw new LabansegException(Status.VersionMismatch, "labanseg: the library has ABI " + abi +
                    ", this binding was written for ABI " + AbiVersion);
            ExpectSize("SegmentEvent", Marshal.SizeOf(typeof(SegmentEvent)), EventSize);
            ExpectSize("Segment", Marshal.SizeOf(typeof(Segment)), SegmentSize);
            ExpectSize("StreamOptions", Marshal.SizeOf(typeof(StreamOptions)), StreamOptionsSize);
            ExpectSize("StreamStats", Marshal.SizeOf(typeof(StreamStats)), StreamStatsSize);
            ExpectSize("SkeletonDesc", Marshal.SizeOf(typeof(SkeletonDesc)), SkeletonDescSize);
            ExpectSize("OfflineOptions", Marshal.SizeOf(typeof(OfflineOptions)), OfflineOptionsSize);
        }

        static void ExpectSize(string type, int size, int expected)
        {
            if (size != expected)
                throw new LabansegException(Status.VersionMismatch, "labanseg: " + type + " is " + size +
                    " bytes, labanseg.h's is " + expected + " (64-bit, ABI " + AbiVersion + ")");
        }

        // s as NUL-terminated UTF-8 (null stays null: the ABI's "none").
        public static byte[] Utf8Z(string s)
        {
            if (s == null) return null;
            var bytes = new byte[Encoding.UTF8.GetByteCount(s) + 1];
            Encoding.UTF8.GetBytes(s, 0, s.Length, bytes, 0);
            return bytes;
        }

        // The NUL-terminated UTF-8 text at p ("" for IntPtr.Zero).
        public static string FromUtf8(IntPtr p)
        {
            if (p == IntPtr.Zero) return "";
            int length = 0;
            while (Marshal.ReadByte(p, length) != 0) ++length;
            var bytes = new byte[length];
            Marshal.Copy(p, bytes, 0, length);
            return Encoding.UTF8.GetString(bytes);
        }

        // What the Effort indexers throw for an index outside [0, count).
        internal static ArgumentOutOfRangeException OutOfRange(string name, int index, int count)
        {
            return new ArgumentOutOfRangeException(name, index, name + " must be in 0.." + (count - 1));
        }
    }
}
