// labanseg_stream.h — Godot 4 (godot-cpp) class LabansegStream over liblabanseg's C ABI.
// NOT BUILT HERE (no Godot/godot-cpp in this repository's CI). GDScript:
//   var s := LabansegStream.new()
//   s.open("res://effort.lsm", bone_names, bone_parents, 60.0)   # -> OK or an error string
//   func _physics_process(_d): s.push(positions, Time.get_ticks_msec() / 1000.0)
//       for e in s.poll():
//           if e.stream == "body" and e.kind == "ended":   # final: act on it
//               print(e.motion, e.limb, e.start_s, e.end_s, e.elements, e.confidence)
// Each motion gets "started" (provisional), then one "ended" (final span and Effort) or
// "cancelled" (retracts the started), sharing e.motion; "ended" comes ~0.37 s after the motion.
#pragma once

#include <godot_cpp/classes/ref_counted.hpp>
#include <godot_cpp/variant/array.hpp>
#include <godot_cpp/variant/packed_float32_array.hpp>
#include <godot_cpp/variant/packed_int32_array.hpp>
#include <godot_cpp/variant/packed_string_array.hpp>

#include "labanseg/labanseg.h"

class LabansegStream : public godot::RefCounted {
  GDCLASS(LabansegStream, godot::RefCounted)

 public:
  ~LabansegStream() override;
  // "" on success, else the plugin's one-line message.
  godot::String open(const godot::String& model_path, const godot::PackedStringArray& names,
                     const godot::PackedInt32Array& parents, double native_fps);
  // positions: joint_count x 3 floats (world, Y up). Returns the labanseg_status.
  int push(const godot::PackedFloat32Array& positions, double timestamp_s);
  // Events as Dictionaries {id, motion, kind ("started"/"ended"/"cancelled"), stream ("limb"/
  // "body"), limb, start_s, end_s, latency_s, effort, elements, confidence, score}; effort,
  // elements, confidence and score are filled for "ended" only.
  godot::Array poll();
  void finish();

 protected:
  static void _bind_methods();

 private:
  void close();
  labanseg_model model_{};
  labanseg_skeleton skeleton_{};
  labanseg_stream stream_{};
};
