// Labanseg.cs — Unity (C#) binding of liblabanseg's C ABI (plugin/include/labanseg/labanseg.h,
// ABI 2) by P/Invoke. NOT BUILT OR RUN HERE (no Unity/Mono in this repository's CI): it is
// written field for field against labanseg.h, whose struct sizes the plugin's own static_asserts
// pin (labanseg_event 152 bytes, labanseg_segment 112, labanseg_stream_options 96). Check with
// Marshal.SizeOf in the Editor once (LabansegNative.CheckLayout below does it).
//
// Install: put liblabanseg.so (Linux), labanseg.dll (Windows) or liblabanseg.dylib (macOS) under
// Assets/Plugins/<platform>/, this file anywhere under Assets/, and the model (effort.lsm) under
// Assets/StreamingAssets/. Usage (a MonoBehaviour per character):
//
//   var model = LabansegModel.Load(Path.Combine(Application.streamingAssetsPath, "effort.lsm"));
//   var skeleton = new LabansegSkeleton(boneNames, parents, 1f / Time.fixedDeltaTime);
//   var stream = new LabansegStream(model, skeleton);
//   void FixedUpdate() {
//     for (int j = 0; j < bones.Length; ++j) { var p = bones[j].position; xyz[3*j] = p.x; ... }
//     stream.Push(xyz, Time.timeAsDouble);
//     foreach (var e in stream.Poll())
//       if (e.Stream == EventStream.Body && e.Kind == EventKind.Ended) OnMotion(e);  // final
//   }
//
// What game code sees: each motion (e.Motion) gets a Started (provisional: a cue at most), then
// exactly one Ended (final span, Effort, Confidence; never revised) or Cancelled (retracts the
// Started). Act on Ended events of the Body stream (no two overlap, as offline `labanseg
// segment`), or of the Limb stream for per-limb reactions. An Ended comes about 0.33 s after the
// motion ends at the defaults: 7 frames (30 Hz) of feature lag + CommitDelayFrames (3); a larger
// CommitDelayFrames or EffortAfterFrames is closer to offline and later, RangesPerSecond spreads the
// work over pushes (0 = all at once) without changing the events.
//
// Unity is left-handed, Y up; the method only needs Y up and consistent units (it normalises the
// body scale and mirrors the left arm itself), so world positions can be passed as they are.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;

namespace Labanseg
{
    public enum Status : int
    {
        Ok = 0, InvalidArgument = 1, InvalidHandle = 2, MissingRole = 3, CorruptData = 4,
        VersionMismatch = 5, BufferTooSmall = 6, Io = 7, OutOfMemory = 8, Internal = 9
    }

    public enum Limb : int { RightArm = 0, LeftArm = 1, RightLeg = 2, LeftLeg = 3, Merged = 4 }
    public enum EventKind : int { Started = 0, Ended = 1, Cancelled = 2 }  // labanseg_event_kind
    public enum EventStream : int { Limb = 0, Body = 1 }                   // labanseg_event_stream

    [StructLayout(LayoutKind.Sequential)] public struct Handle { public ulong Id; }

    [StructLayout(LayoutKind.Sequential)]
    public struct SkeletonDesc
    {
        public uint StructSize;
        public int JointCount;
        public IntPtr JointNames;   // const char* const*  (UTF-8)
        public IntPtr Parents;      // const int32_t* or IntPtr.Zero
        public double NativeFps;
        public IntPtr Roles;        // const labanseg_role_map* or IntPtr.Zero
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct StreamOptions
    {
        public uint StructSize;
        public int Limbs;            // 0 arms and legs when the legs are mapped, else arms; 2; 4
        public int LimbStreams, BodyStream;  // 1/0: per-limb decoders, the body decoder
        public int CommitDelayFrames, EffortWindowFrames, EffortAfterFrames;  // 30 Hz frames
        public int EventCapacity, ScaleFrames, ConfidenceWindow;
        public double PrunedSpeedThreshold, SpeedSigmaS, SelectThreshold, MinPeakSpeed, LengthPriorS, MaxGapS;
        public double RangesPerSecond;  // work budget, shifted ranges per second of input; 0 = none
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct SegmentEvent
    {
        public uint Id, Motion;      // Motion: a Started and its Ended/Cancelled share it
        public EventKind Kind;
        public EventStream Stream;
        public Limb Limb;
        public int Label;            // -1: no motion classifier
        public double StartS, EndS, ConfirmedS, LatencyS;
        public long StartFrame30, EndFrame30, StartNativeFrame, EndNativeFrame;
        // Ended only (zeros otherwise):
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 12)] public float[] Effort;
        public float Confidence, Score, Deviation;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 4)] public sbyte[] ElementPerFactor;

        // Winning element of a factor (0 Space, 1 Time, 2 Weight, 3 Flow): 0 indulging, 1 neutral,
        // 2 condensing (e.g. Element(1) == 2 is Sudden).
        public int Element(int factor) => ElementPerFactor[factor];
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Segment
    {
        public Limb Limb;
        public int HasEffort;
        public long StartFrame30, EndFrame30, StartNativeFrame, EndNativeFrame;
        public double StartS, EndS, Confidence;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 12)] public float[] Effort;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct OfflineOptions
    {
        public uint StructSize;
        public int Threads;
        [MarshalAs(UnmanagedType.LPUTF8Str)] public string Method;
        [MarshalAs(UnmanagedType.LPUTF8Str)] public string Params;
    }

    public static class LabansegNative
    {
        const string Lib = "labanseg";  // liblabanseg.so / labanseg.dll / liblabanseg.dylib
        public const uint AbiVersion = 2;

        [DllImport(Lib)] public static extern uint labanseg_abi_version();
        [DllImport(Lib)] public static extern IntPtr labanseg_last_error_message();
        [DllImport(Lib)] public static extern Status labanseg_model_load_file(
            [MarshalAs(UnmanagedType.LPUTF8Str)] string path, out Handle model);
        [DllImport(Lib)] public static extern Status labanseg_model_load_memory(byte[] bytes, UIntPtr size, out Handle model);
        [DllImport(Lib)] public static extern Status labanseg_model_free(Handle model);
        [DllImport(Lib)] public static extern Status labanseg_skeleton_create(ref SkeletonDesc desc, out Handle skeleton);
        [DllImport(Lib)] public static extern Status labanseg_skeleton_free(Handle skeleton);
        [DllImport(Lib)] public static extern Status labanseg_stream_options_default(out StreamOptions options);
        [DllImport(Lib)] public static extern Status labanseg_stream_create(Handle model, Handle skeleton,
            ref StreamOptions options, out Handle stream);
        [DllImport(Lib)] public static extern Status labanseg_stream_push(Handle stream, float[] xyz, UIntPtr count, double t);
        [DllImport(Lib)] public static extern Status labanseg_stream_poll(Handle stream, [Out] SegmentEvent[] events,
            UIntPtr capacity, UIntPtr eventSize, out UIntPtr count);
        [DllImport(Lib)] public static extern Status labanseg_stream_finish(Handle stream);
        [DllImport(Lib)] public static extern Status labanseg_stream_free(Handle stream);
        [DllImport(Lib)] public static extern Status labanseg_segment_take(Handle model, Handle skeleton, float[] xyz,
            UIntPtr floatCount, UIntPtr frameCount, ref OfflineOptions options, out Handle segmentation);
        [DllImport(Lib)] public static extern Status labanseg_segmentation_count(Handle segmentation, out UIntPtr count);
        [DllImport(Lib)] public static extern Status labanseg_segmentation_get(Handle segmentation, UIntPtr first,
            UIntPtr count, [Out] Segment[] segments, UIntPtr segmentSize);
        [DllImport(Lib)] public static extern Status labanseg_segmentation_free(Handle segmentation);

        public static string LastError() => Marshal.PtrToStringUTF8(labanseg_last_error_message()) ?? "";

        public static void Check(Status s)
        {
            if (s != Status.Ok) throw new InvalidOperationException($"labanseg: {s}: {LastError()}");
        }

        // The layouts labanseg.h pins; call once (e.g. from an Editor test).
        public static void CheckLayout()
        {
            if (labanseg_abi_version() != AbiVersion) throw new InvalidOperationException("labanseg ABI mismatch");
            if (Marshal.SizeOf<SegmentEvent>() != 152 || Marshal.SizeOf<Segment>() != 112 ||
                Marshal.SizeOf<StreamOptions>() != 96 || Marshal.SizeOf<SkeletonDesc>() != 40)
                throw new InvalidOperationException("labanseg struct layout mismatch");
        }
    }

    public sealed class LabansegModel : IDisposable
    {
        internal Handle H;
        LabansegModel(Handle h) { H = h; }
        public static LabansegModel Load(string path)
        {
            LabansegNative.Check(LabansegNative.labanseg_model_load_file(path, out var h));
            return new LabansegModel(h);
        }
        public void Dispose() { LabansegNative.labanseg_model_free(H); H = default; }
    }

    public sealed class LabansegSkeleton : IDisposable
    {
        internal Handle H;
        public readonly int JointCount;
        public LabansegSkeleton(string[] jointNames, int[] parents, double nativeFps)
        {
            JointCount = jointNames.Length;
            var utf8 = new IntPtr[jointNames.Length];
            var names = GCHandle.Alloc(utf8, GCHandleType.Pinned);
            var par = parents != null ? GCHandle.Alloc(parents, GCHandleType.Pinned) : default;
            try
            {
                for (int i = 0; i < jointNames.Length; ++i) utf8[i] = Marshal.StringToCoTaskMemUTF8(jointNames[i]);
                var desc = new SkeletonDesc
                {
                    StructSize = (uint)Marshal.SizeOf<SkeletonDesc>(), JointCount = jointNames.Length,
                    JointNames = names.AddrOfPinnedObject(),
                    Parents = parents != null ? par.AddrOfPinnedObject() : IntPtr.Zero,
                    NativeFps = nativeFps, Roles = IntPtr.Zero
                };
                LabansegNative.Check(LabansegNative.labanseg_skeleton_create(ref desc, out H));
            }
            finally
            {
                foreach (var p in utf8) if (p != IntPtr.Zero) Marshal.FreeCoTaskMem(p);
                names.Free();
                if (parents != null) par.Free();
            }
        }
        public void Dispose() { LabansegNative.labanseg_skeleton_free(H); H = default; }
    }

    public sealed class LabansegStream : IDisposable
    {
        Handle h;
        readonly SegmentEvent[] buffer = new SegmentEvent[16];
        readonly int floats;
        // limbStreams: false when only the body stream's events are wanted (less work).
        public LabansegStream(LabansegModel model, LabansegSkeleton skeleton, bool limbStreams = true)
        {
            LabansegNative.Check(LabansegNative.labanseg_stream_options_default(out var options));
            options.LimbStreams = limbStreams ? 1 : 0;
            LabansegNative.Check(LabansegNative.labanseg_stream_create(model.H, skeleton.H, ref options, out h));
            floats = skeleton.JointCount * 3;
        }
        // xyz: joint_count x 3 world positions; t: seconds (increasing). Odd frames are counted,
        // not errors; a wrong size is.
        public void Push(float[] xyz, double t) =>
            LabansegNative.Check(LabansegNative.labanseg_stream_push(h, xyz, (UIntPtr)floats, t));
        public IEnumerable<SegmentEvent> Poll()
        {
            for (;;)
            {
                LabansegNative.Check(LabansegNative.labanseg_stream_poll(h, buffer, (UIntPtr)buffer.Length,
                    (UIntPtr)Marshal.SizeOf<SegmentEvent>(), out var n));
                for (int i = 0; i < (int)n; ++i) yield return buffer[i];
                if ((int)n < buffer.Length) yield break;
            }
        }
        public void Finish() => LabansegNative.Check(LabansegNative.labanseg_stream_finish(h));
        public void Dispose() { LabansegNative.labanseg_stream_free(h); h = default; }
    }
}
