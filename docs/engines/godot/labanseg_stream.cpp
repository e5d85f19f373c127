// labanseg_stream.cpp — see labanseg_stream.h. NOT BUILT HERE.
#include "labanseg_stream.h"

#include <godot_cpp/core/class_db.hpp>
#include <godot_cpp/godot.hpp>
#include <vector>

using namespace godot;

LabansegStream::~LabansegStream() { close(); }

void LabansegStream::close() {
  labanseg_stream_free(stream_);
  labanseg_skeleton_free(skeleton_);
  labanseg_model_free(model_);
  stream_ = {};
  skeleton_ = {};
  model_ = {};
}

String LabansegStream::open(const String& model_path, const PackedStringArray& names, const PackedInt32Array& parents,
                            double native_fps) {
  close();
  if (labanseg_abi_version() != LABANSEG_ABI_VERSION) return "liblabanseg ABI mismatch";
  const CharString path = model_path.utf8();
  std::vector<CharString> utf8;
  std::vector<const char*> ptrs;
  for (int i = 0; i < names.size(); ++i) utf8.push_back(names[i].utf8());
  for (const CharString& s : utf8) ptrs.push_back(s.get_data());
  labanseg_skeleton_desc desc{};
  desc.struct_size = sizeof desc;
  desc.joint_count = static_cast<int32_t>(ptrs.size());
  desc.joint_names = ptrs.data();
  desc.parents = parents.size() == names.size() ? parents.ptr() : nullptr;
  desc.native_fps = native_fps;
  if (labanseg_model_load_file(path.get_data(), &model_) != LABANSEG_OK ||
      labanseg_skeleton_create(&desc, &skeleton_) != LABANSEG_OK ||
      labanseg_stream_create(model_, skeleton_, nullptr, &stream_) != LABANSEG_OK) {
    return String::utf8(labanseg_last_error_message());
  }
  return "";
}

int LabansegStream::push(const PackedFloat32Array& positions, double timestamp_s) {
  return labanseg_stream_push(stream_, positions.ptr(), static_cast<size_t>(positions.size()), timestamp_s);
}

Array LabansegStream::poll() {
  Array out;
  labanseg_event events[16];
  size_t n = 0;
  while (labanseg_stream_poll(stream_, events, 16, sizeof(labanseg_event), &n) == LABANSEG_OK && n > 0) {
    for (size_t k = 0; k < n; ++k) {
      const labanseg_event& e = events[k];
      Dictionary d;
      d["id"] = static_cast<int64_t>(e.id);
      d["motion"] = static_cast<int64_t>(e.motion);
      d["kind"] = String(labanseg_event_kind_name(e.kind));
      d["stream"] = String(e.stream == LABANSEG_STREAM_BODY ? "body" : "limb");
      d["limb"] = String(labanseg_limb_name(e.limb));
      d["start_s"] = e.start_s;
      d["end_s"] = e.end_s;
      d["latency_s"] = e.latency_s;
      PackedFloat32Array effort;
      for (float v : e.effort) effort.push_back(v);
      PackedInt32Array elements;
      for (int8_t v : e.element) elements.push_back(v);
      d["effort"] = effort;
      d["elements"] = elements;
      d["confidence"] = e.confidence;
      d["score"] = e.score;
      out.push_back(d);
    }
  }
  return out;
}

void LabansegStream::finish() { labanseg_stream_finish(stream_); }

void LabansegStream::_bind_methods() {
  ClassDB::bind_method(D_METHOD("open", "model_path", "names", "parents", "native_fps"), &LabansegStream::open);
  ClassDB::bind_method(D_METHOD("push", "positions", "timestamp_s"), &LabansegStream::push);
  ClassDB::bind_method(D_METHOD("poll"), &LabansegStream::poll);
  ClassDB::bind_method(D_METHOD("finish"), &LabansegStream::finish);
}

// Registration (the entry_symbol of labanseg.gdextension).
static void initialize(ModuleInitializationLevel level) {
  if (level == MODULE_INITIALIZATION_LEVEL_SCENE) ClassDB::register_class<LabansegStream>();
}
static void uninitialize(ModuleInitializationLevel) {}

extern "C" GDExtensionBool GDE_EXPORT labanseg_godot_init(GDExtensionInterfaceGetProcAddress get_proc,
                                                          GDExtensionClassLibraryPtr library,
                                                          GDExtensionInitialization* init) {
  GDExtensionBinding::InitObject object(get_proc, library, init);
  object.register_initializer(initialize);
  object.register_terminator(uninitialize);
  object.set_minimum_library_initialization_level(MODULE_INITIALIZATION_LEVEL_SCENE);
  return object.init();
}
