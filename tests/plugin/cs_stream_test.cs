// cs_stream_test: the Unity binding (plugin/bindings/unity/*.cs) run by Mono against
// liblabanseg, as a Unity game would use it, checked against the C++ library.
//
//   mono cs_stream_test.exe MODEL PREFIX     (liblabanseg.so on LD_LIBRARY_PATH)
//
// PREFIX.positions / .events / .segments come from plugin_reference (tests/plugin). The program
// checks CheckLayout(), streams the take through LabansegStream (t = frame / fps, polls after
// every push until the queue is empty, Finish at the end) and requires the C++ runtime's events:
// the same count and, event by event, the same spans, the same kinds, motion ids, streams and
// limbs, the same Effort (elements and outputs), bit for bit. It checks that push + poll allocate
// no managed memory after warm-up, that LabansegOffline gives the reference's offline segments,
// and that misuse (a missing or corrupt model, a wrong struct size, a wrong-sized push, a
// skeleton without roles, a disposed object) throws LabansegException with the library's
// message. It streams the take a second time with joint names nothing detects and the role map
// read back from the first skeleton passed explicitly, and requires the same events. It prints the per-frame cost of push + poll measured from C# (cs_push_cost.cs).
// A missing PREFIX.positions (no shared data) prints SKIPPED and exits 0, or 1 under
// LABANSEG_REQUIRE_DATA=1. Exit code 0 when everything holds.
using System;
using System.Collections.Generic;
using System.IO;
using Labanseg;

static class CsStreamTest
{
    static int failures;

    static void Expect(bool condition, string what)
    {
        if (condition) return;
        ++failures;
        Console.Error.WriteLine("FAIL: " + what);
    }

    static int Main(string[] args)
    {
        if (args.Length != 2)
        {
            Console.Error.WriteLine("usage: mono cs_stream_test.exe MODEL PREFIX");
            return 2;
        }
        string modelPath = args[0], prefix = args[1];
        if (!File.Exists(prefix + ".positions"))
        {
            if (Environment.GetEnvironmentVariable("LABANSEG_REQUIRE_DATA") == "1")
            {
                Console.Error.WriteLine("FAIL: " + prefix + ".positions missing (shared data required)");
                return 1;
            }
            Console.WriteLine("SKIPPED (no positions at " + prefix + ".positions: shared data missing)");
            return 0;
        }

        LabansegNative.CheckLayout();
        Console.WriteLine("layout: library " + LabansegNative.FromUtf8(LabansegNative.labanseg_version_string()) +
            ", ABI " + LabansegNative.labanseg_abi_version() + "; SegmentEvent " + LabansegNative.EventSize +
            " bytes, Segment " + LabansegNative.SegmentSize + ", StreamOptions " + LabansegNative.StreamOptionsSize +
            ", StreamStats " + LabansegNative.StreamStatsSize + ", SkeletonDesc " + LabansegNative.SkeletonDescSize);

        var take = ReferenceTake.Read(prefix + ".positions");
        Console.WriteLine(take.Names.Length + " joints, " + take.Frames + " frames at " + take.Fps + " Hz");
        var expected = ReferenceFiles.ReadEvents(prefix + ".events");
        using (var model = LabansegModel.Load(modelPath))
        using (var skeleton = new LabansegSkeleton(take.Names, take.Parents, take.Fps))
        {
            StreamAndCompare(model, skeleton, take, expected);
            ExplicitRolesAndCompare(model, skeleton.Roles, take, expected);
            OfflineAndCompare(model, skeleton, take, ReferenceFiles.ReadSegments(prefix + ".segments"));
            Misuse(model, skeleton, take, modelPath);
        }
        Console.WriteLine("cs_stream_test: " + (failures == 0 ? "OK" : "FAILED"));
        return failures == 0 ? 0 : 1;
    }

    // [SECTION] The stream against the C++ runtime's events

    static void StreamAndCompare(LabansegModel model, LabansegSkeleton skeleton, ReferenceTake take,
        List<SegmentEvent> expected)
    {
        using (var stream = new LabansegStream(model, skeleton))
        {
            var run = PushCost.StreamTake(stream, take);
            run.Print();
            Expect(run.AllocatedBytes == 0, "push + poll allocated " + run.AllocatedBytes +
                " bytes of managed memory after warm-up (expected none)");
            PushCost.PrintRoundTrip(stream);
            CompareEvents("detected roles", run.Events, expected);
            StreamStats stats = stream.Stats;
            Expect(stats.FramesPushed == (ulong)take.Frames, "stats: " + stats.FramesPushed + " frames pushed");
            Expect(stats.EventsConfirmed == (ulong)run.Events.Count, "stats: " + stats.EventsConfirmed +
                " events confirmed");
        }
    }

    // Joint names nothing detects ("joint0", ...) with the role map read back from the named
    // skeleton passed explicitly: MissingRole without the map, the same events with it.
    static void ExplicitRolesAndCompare(LabansegModel model, RoleMap detected, ReferenceTake take,
        List<SegmentEvent> expected)
    {
        string mapped = "";
        for (Role r = Role.Sternum; r <= Role.RightAnkle; ++r)
        {
            if (detected.IsMapped(r)) mapped += " " + RoleMap.Name(r) + "=" + take.Names[detected.Joints(r)[0]];
            Expect(r >= (Role)LabansegNative.RequiredRoleCount || detected.IsMapped(r), "role " + r + " unmapped");
        }
        Console.WriteLine("roles read back:" + mapped);
        var anonymous = new string[take.Names.Length];
        for (int j = 0; j < anonymous.Length; ++j) anonymous[j] = "joint" + j;
        using (var unnamed = new LabansegSkeleton(anonymous, take.Parents, take.Fps))
            ExpectThrows("joints named joint0.. without a role map", Status.MissingRole, "sternum",
                () => new LabansegStream(model, unnamed).Dispose());
        using (var skeleton = new LabansegSkeleton(anonymous, take.Parents, take.Fps, detected))
        using (var stream = new LabansegStream(model, skeleton))
            CompareEvents("explicit role map", PushCost.StreamTake(stream, take).Events, expected);
    }

    // The same count, and event by event the same fields, bit for bit.
    static void CompareEvents(string run, List<SegmentEvent> got, List<SegmentEvent> expected)
    {
        int spans = 0, kinds = 0, efforts = 0, equal = 0, bodyEnded = 0;
        for (int i = 0; i < Math.Min(got.Count, expected.Count); ++i)
        {
            SegmentEvent a = got[i], b = expected[i];
            bool span = a.StartS == b.StartS && a.EndS == b.EndS && a.StartFrame30 == b.StartFrame30 &&
                a.EndFrame30 == b.EndFrame30 && a.StartNativeFrame == b.StartNativeFrame &&
                a.EndNativeFrame == b.EndNativeFrame;
            bool kind = a.Id == b.Id && a.Motion == b.Motion && a.Kind == b.Kind && a.Stream == b.Stream &&
                a.Limb == b.Limb && a.Label == b.Label && a.ConfirmedS == b.ConfirmedS && a.LatencyS == b.LatencyS;
            bool effort = SameEffort(a, b);
            if (span) ++spans;
            if (kind) ++kinds;
            if (effort) ++efforts;
            if (span && kind && effort) ++equal;
            else if (equal == i) Console.Error.WriteLine("first difference at event #" + a.Id + ": " + Describe(a) +
                " | reference " + Describe(b));
            if (a.Stream == EventStream.Body && a.Kind == EventKind.Ended) ++bodyEnded;
        }
        Console.WriteLine("events (" + run + "): " + got.Count + " from C#, " + expected.Count +
            " from the C++ runtime; equal: " +
            spans + " spans, " + kinds + " kinds/motion ids/streams/limbs, " + efforts + " Effort (elements, outputs, " +
            "confidence), " + equal + " whole events; " + bodyEnded + " body motions ended");
        Expect(got.Count == expected.Count, run + ": event count " + got.Count + ", the C++ runtime's " +
            expected.Count);
        Expect(got.Count > 0 && equal == got.Count, run + ": " + equal + " of " + got.Count +
            " events equal the C++ runtime's");
        Expect(bodyEnded > 0, run + ": no ended event of the body stream");
    }

    static bool SameEffort(SegmentEvent a, SegmentEvent b)
    {
        if (a.Confidence != b.Confidence || a.Score != b.Score || a.Deviation != b.Deviation) return false;
        for (int f = 0; f < 4; ++f)
        {
            if (a.Element[f] != b.Element[f]) return false;
            for (int e = 0; e < 3; ++e)
                if (a.Effort[f][e] != b.Effort[f][e]) return false;
        }
        return true;
    }

    // "ended body right_arm motion 7 1.23-2.34 s sudden strong".
    static string Describe(SegmentEvent e)
    {
        string words = "";
        for (int f = 0; f < 4; ++f)
            if (e.Element[f] != 1)
                words += " " + LabansegNative.FromUtf8(LabansegNative.labanseg_effort_element_name(f, e.Element[f]));
        return LabansegNative.FromUtf8(LabansegNative.labanseg_event_kind_name((int)e.Kind)) + " " + e.Stream + " " +
            LabansegNative.FromUtf8(LabansegNative.labanseg_limb_name((int)e.Limb)) + " motion " + e.Motion + " " +
            e.StartS.ToString("F3") + "-" + e.EndS.ToString("F3") + " s" + words;
    }

    // [SECTION] Offline segmentation against make_method("lma")

    static void OfflineAndCompare(LabansegModel model, LabansegSkeleton skeleton, ReferenceTake take,
        List<Segment> expected)
    {
        Segment[] got = LabansegOffline.SegmentTake(model, skeleton, take.Xyz, take.Frames, "lma");
        int same = 0;
        double maxEffortDiff = 0, maxConfidenceDiff = 0;
        for (int i = 0; i < Math.Min(got.Length, expected.Count); ++i)
        {
            Segment a = got[i], b = expected[i];
            if (a.Limb == b.Limb && a.HasEffort == b.HasEffort && a.StartFrame30 == b.StartFrame30 &&
                a.EndFrame30 == b.EndFrame30 && a.StartNativeFrame == b.StartNativeFrame &&
                a.EndNativeFrame == b.EndNativeFrame && a.StartS == b.StartS && a.EndS == b.EndS) ++same;
            for (int f = 0; f < 4; ++f)
                for (int e = 0; e < 3; ++e)
                    maxEffortDiff = Math.Max(maxEffortDiff, Math.Abs(a.Effort[f][e] - b.Effort[f][e]));
            maxConfidenceDiff = Math.Max(maxConfidenceDiff, Math.Abs(a.Confidence - b.Confidence));
        }
        // Effort within 1e-4, as c_stream_test: the plugin gets float positions, the reference
        // double forward kinematics.
        Console.WriteLine("offline lma: " + got.Length + " segments (reference " + expected.Count + "), " + same +
            " with the same bounds and limb; max |Effort diff| " + maxEffortDiff.ToString("G3") +
            ", max |confidence diff| " + maxConfidenceDiff.ToString("G3"));
        Expect(got.Length > 0 && got.Length == expected.Count && same == got.Length,
            "offline segments differ from the reference");
        Expect(maxEffortDiff <= 1e-4 && maxConfidenceDiff <= 1e-4, "offline Effort or confidence beyond 1e-4");
    }

    // [SECTION] Misuse: a LabansegException with the library's message, the host keeps running

    static void Misuse(LabansegModel model, LabansegSkeleton skeleton, ReferenceTake take, string modelPath)
    {
        string missing = Path.Combine(Path.GetDirectoryName(Path.GetFullPath(modelPath)), "no_such_model.lsm");
        ExpectThrows("missing model file", Status.Io, missing, () => LabansegModel.Load(missing).Dispose());
        ExpectThrows("corrupt model bytes", Status.CorruptData, "labanseg_model_load_memory",
            () => LabansegModel.Load(new byte[64]).Dispose());
        ExpectThrows("options without StructSize", Status.InvalidArgument, "struct_size",
            () => new LabansegStream(model, skeleton, new StreamOptions()).Dispose());
        var outOfRange = new RoleMap();
        outOfRange.Set(Role.Head, take.Names.Length);
        ExpectThrows("role map naming a joint out of range", Status.InvalidArgument, "head",
            () => new LabansegSkeleton(take.Names, take.Parents, take.Fps, outOfRange).Dispose());
        ExpectThrows("parents of another length", null, "parents",
            () => new LabansegSkeleton(new[] { "a", "b" }, new[] { -1 }, 30).Dispose());

        var stream = new LabansegStream(model, skeleton);
        var frame = new float[take.FloatsPerFrame];
        Array.Copy(take.Xyz, frame, frame.Length);
        ExpectThrows("wrong-sized push", Status.InvalidArgument, "expected " + take.FloatsPerFrame,
            () => stream.Push(new float[take.FloatsPerFrame - 1], 0));
        ExpectThrows("event size of another layout", Status.InvalidArgument, "event_size", () =>
        {
            UIntPtr n;
            LabansegNative.Check(LabansegNative.labanseg_stream_poll(stream.NativeHandle, IntPtr.Zero, UIntPtr.Zero,
                (UIntPtr)(LabansegNative.EventSize - 4), out n));
        });
        stream.Push(frame, 0);  // still usable after those
        stream.Dispose();
        stream.Dispose();       // twice is allowed (IDisposable), frees once
        ExpectThrows("push after Dispose", Status.InvalidHandle, "freed", () => stream.Push(frame, 1));
        ExpectThrows("poll after Dispose", Status.InvalidHandle, "freed", () => stream.Poll(new SegmentEvent[4]));
    }

    // what must throw a LabansegException of `status` (null: an ArgumentException of the binding)
    // whose message contains `needle`.
    static void ExpectThrows(string what, Status? status, string needle, Action action)
    {
        try
        {
            action();
        }
        catch (LabansegException e)
        {
            Console.WriteLine("misuse: " + what + " -> LabansegException " + e.Status + ": " + e.Message);
            Expect(status == e.Status && e.Message.Contains(needle), what + ": " + e.Status + " " + e.Message);
            return;
        }
        catch (ArgumentException e)
        {
            Console.WriteLine("misuse: " + what + " -> " + e.GetType().Name + ": " + e.Message.Split('\n')[0]);
            Expect(status == null && e.Message.Contains(needle), what + ": " + e.Message);
            return;
        }
        Expect(false, what + ": no exception");
    }
}
