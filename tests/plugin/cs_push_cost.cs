// cs_push_cost.cs — streams a take through LabansegStream as a game's tick would (one Push, then
// Poll until the queue is empty) and measures, from C#, what that costs the calling thread:
// Stopwatch time of each frame's push + polls (the library's work included) and the managed
// bytes they allocate; and the round trip of calls that do almost nothing in C (the binding's
// own share of each call). Printed, never asserted as timings (the machine is shared).
using System;
using System.Collections.Generic;
using System.Diagnostics;
using Labanseg;

sealed class StreamRun
{
    public readonly List<SegmentEvent> Events = new List<SegmentEvent>();
    public long[] FrameTicks;     // Stopwatch ticks of each pushed frame's push + polls
    public long AllocatedBytes;   // managed bytes push + poll allocated after the warm-up frames

    // The distribution over the frames after the warm-up.
    public void Print()
    {
        if (FrameTicks.Length <= PushCost.WarmUpFrames) return;
        var us = new double[FrameTicks.Length - PushCost.WarmUpFrames];
        double sum = 0;
        for (int i = 0; i < us.Length; ++i)
        {
            us[i] = FrameTicks[PushCost.WarmUpFrames + i] * 1e6 / Stopwatch.Frequency;
            sum += us[i];
        }
        Array.Sort(us);
        Console.WriteLine("push+poll from C#, one character, " + us.Length + " frames after the warm-up: median " +
            PushCost.Us(us[us.Length / 2]) + ", p99 " + PushCost.Us(us[(int)(0.99 * (us.Length - 1))]) +
            ", max " + PushCost.Us(us[us.Length - 1]) + ", mean " + PushCost.Us(sum / us.Length) +
            " per frame (wall time); " + AllocatedBytes + " managed bytes allocated after " +
            PushCost.WarmUpFrames + " warm-up frames");
    }
}

static class PushCost
{
    public const int WarmUpFrames = 120;  // 1 s at 120 Hz: the first calls JIT-compile the wrappers and stubs

    public static string Us(double microseconds) { return microseconds.ToString("F1") + " us"; }

    // t = frame / fps; Finish after the last frame, then poll until the queue is empty.
    public static StreamRun StreamTake(LabansegStream stream, ReferenceTake take)
    {
        var run = new StreamRun { FrameTicks = new long[take.Frames] };
        var frame = new float[take.FloatsPerFrame];
        var events = new SegmentEvent[16];
        for (int f = 0; f <= take.Frames; ++f)
        {
            bool finish = f == take.Frames;
            if (!finish) Array.Copy(take.Xyz, f * frame.Length, frame, 0, frame.Length);
            long ticks = 0;
            for (int call = 0; ; ++call)
            {
                long bytes = GC.GetAllocatedBytesForCurrentThread();
                long start = Stopwatch.GetTimestamp();
                if (call == 0 && !finish) stream.Push(frame, f / take.Fps);
                if (call == 0 && finish) stream.Finish();
                int n = stream.Poll(events);
                ticks += Stopwatch.GetTimestamp() - start;
                if (f >= WarmUpFrames) run.AllocatedBytes += GC.GetAllocatedBytesForCurrentThread() - bytes;
                for (int i = 0; i < n; ++i) run.Events.Add(events[i]);
                if (n < events.Length) break;
            }
            if (!finish) run.FrameTicks[f] = ticks;
        }
        return run;
    }

    // Median per call over batches: an empty Poll (handle lookup, lock, no events) and
    // labanseg_abi_version (a bare P/Invoke transition). `stream` must have nothing queued.
    public static void PrintRoundTrip(LabansegStream stream)
    {
        var events = new SegmentEvent[16];
        double poll = MedianNs(() => stream.Poll(events));
        double abi = MedianNs(() => LabansegNative.labanseg_abi_version());
        Console.WriteLine("round trip from C#: empty Poll " + poll.ToString("F0") + " ns, labanseg_abi_version " +
            abi.ToString("F0") + " ns per call (median of 200 batches of 1000)");
    }

    static double MedianNs(Action call)
    {
        const int Batches = 200, Calls = 1000;
        var ns = new double[Batches];
        for (int b = 0; b < Batches; ++b)
        {
            long start = Stopwatch.GetTimestamp();
            for (int i = 0; i < Calls; ++i) call();
            ns[b] = (Stopwatch.GetTimestamp() - start) * 1e9 / Stopwatch.Frequency / Calls;
        }
        Array.Sort(ns);
        return ns[Batches / 2];
    }
}
