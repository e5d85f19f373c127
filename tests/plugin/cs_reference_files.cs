// cs_reference_files.cs — readers of what plugin_reference (tests/plugin/plugin_reference.cpp)
// writes, for cs_stream_test.cs: PREFIX.positions (the take's joint world positions), .events
// (the C++ runtime's events for them) and .segments (offline lma). Numbers in the text files are
// %.17g of the value widened to double, so they parse back exactly.
using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Text;
using Labanseg;

// The take as the plugin is fed it: "LSPOS001" | u32 joints | u32 frames | f64 fps | per joint:
// u32 name length, name bytes, i32 parent | f32 xyz[frames][joints][3] (little-endian).
sealed class ReferenceTake
{
    public string[] Names;
    public int[] Parents;
    public double Fps;            // native rate, Hz
    public int Frames;
    public float[] Xyz;           // Frames x joints x 3, frame-major

    public int FloatsPerFrame { get { return 3 * Names.Length; } }

    public static ReferenceTake Read(string path)
    {
        using (var r = new BinaryReader(File.OpenRead(path)))
        {
            if (Encoding.ASCII.GetString(r.ReadBytes(8)) != "LSPOS001")
                throw new InvalidDataException(path + ": not a positions file");
            int joints = (int)r.ReadUInt32();
            var take = new ReferenceTake { Names = new string[joints], Parents = new int[joints] };
            take.Frames = (int)r.ReadUInt32();
            take.Fps = r.ReadDouble();
            for (int j = 0; j < joints; ++j)
            {
                take.Names[j] = Encoding.UTF8.GetString(r.ReadBytes((int)r.ReadUInt32()));
                take.Parents[j] = r.ReadInt32();
            }
            take.Xyz = new float[take.Frames * take.FloatsPerFrame];
            for (int i = 0; i < take.Xyz.Length; ++i) take.Xyz[i] = r.ReadSingle();
            return take;
        }
    }
}

static class ReferenceFiles
{
    // One event per line, labanseg_event's fields in order (plugin_reference's print_event).
    public static List<SegmentEvent> ReadEvents(string path)
    {
        var events = new List<SegmentEvent>();
        foreach (string line in File.ReadAllLines(path))
        {
            var v = new Fields(line, 33);
            var e = new SegmentEvent
            {
                Id = (uint)v.Long(), Motion = (uint)v.Long(), Kind = (EventKind)v.Long(),
                Stream = (EventStream)v.Long(), Limb = (Limb)v.Long(), Label = (int)v.Long(),
                StartS = v.Double(), EndS = v.Double(), ConfirmedS = v.Double(), LatencyS = v.Double(),
                StartFrame30 = v.Long(), EndFrame30 = v.Long(),
                StartNativeFrame = v.Long(), EndNativeFrame = v.Long(),
                Effort = v.Effort(),
                Confidence = v.Float(), Score = v.Float(), Deviation = v.Float(),
                Element = new EffortElements
                {
                    Space = (sbyte)v.Long(), Time = (sbyte)v.Long(), Weight = (sbyte)v.Long(), Flow = (sbyte)v.Long()
                }
            };
            events.Add(e);
        }
        return events;
    }

    // One segment per line: limb has_effort start_frame30 end_frame30 start_native_frame
    // end_native_frame start_s end_s confidence effort[12].
    public static List<Segment> ReadSegments(string path)
    {
        var segments = new List<Segment>();
        foreach (string line in File.ReadAllLines(path))
        {
            var v = new Fields(line, 21);
            segments.Add(new Segment
            {
                Limb = (Limb)v.Long(), HasEffort = (int)v.Long(),
                StartFrame30 = v.Long(), EndFrame30 = v.Long(),
                StartNativeFrame = v.Long(), EndNativeFrame = v.Long(),
                StartS = v.Double(), EndS = v.Double(), Confidence = v.Double(),
                Effort = v.Effort()
            });
        }
        return segments;
    }

    // The whitespace-separated numbers of one line, read in order.
    sealed class Fields
    {
        readonly string[] words;
        int next;

        public Fields(string line, int expected)
        {
            words = line.Split((char[])null, StringSplitOptions.RemoveEmptyEntries);
            if (words.Length != expected)
                throw new InvalidDataException("reference line has " + words.Length + " fields, expected " +
                    expected + ": " + line);
        }

        public long Long() { return long.Parse(words[next++], CultureInfo.InvariantCulture); }
        public double Double() { return double.Parse(words[next++], CultureInfo.InvariantCulture); }
        public float Float() { return (float)Double(); }

        public EffortOutputs Effort()
        {
            return new EffortOutputs { Space = Factor(), Time = Factor(), Weight = Factor(), Flow = Factor() };
        }

        FactorOutputs Factor()
        {
            return new FactorOutputs { Indulging = Float(), Neutral = Float(), Condensing = Float() };
        }
    }
}
