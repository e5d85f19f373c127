#include "labanseg/authoring/segmentation/segments_file.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

namespace {
constexpr const char* kFormat = "labanseg-segments";
constexpr int kVersion = 1;
}  // namespace

int winning_element(const Segment& segment, EffortFactor factor) {
  const float* outputs3 = &segment.effort[static_cast<std::size_t>(static_cast<int>(factor) * kEffortElementCount)];
  int best = 0;
  for (int e = 1; e < kEffortElementCount; ++e) {
    if (outputs3[e] > outputs3[best]) best = e;
  }
  return best;
}

SegmentsFile make_segments_file(const std::string& take_path, const BodyTracks& tracks,
                                const std::string& method, const MethodParams& params,
                                const std::vector<Segment>& segments) {
  SegmentsFile file;
  file.take = take_path;
  file.native_fps = tracks.native_fps;
  file.native_frames = tracks.native_frame_count;
  file.classifier_fps = tracks.fps;
  file.method = method;
  file.parameters = params;
  int id = 1;
  for (const Segment& s : segments) {
    StoredSegment stored;
    stored.id = id++;
    stored.start_frame = tracks.native_frame(s.start_frame30) + 1;
    stored.end_frame = tracks.native_frame(s.end_frame30) + 1;
    stored.start_s = tracks.time_s(s.start_frame30);
    stored.end_s = tracks.time_s(s.end_frame30);
    stored.segment = s;
    file.segments.push_back(stored);
  }
  return file;
}

std::string segments_to_json(const SegmentsFile& file) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["take"] = file.take;
  j["native_fps"] = file.native_fps;
  j["native_frames"] = file.native_frames;
  j["classifier_fps"] = file.classifier_fps;
  j["method"] = file.method;
  j["parameters"] = nlohmann::json::object();
  for (const auto& [name, value] : file.parameters) j["parameters"][name] = value;
  j["segments"] = nlohmann::json::array();
  for (const StoredSegment& s : file.segments) {
    nlohmann::json js;
    js["id"] = s.id;
    js["start_frame"] = s.start_frame;
    js["end_frame"] = s.end_frame;
    js["start_s"] = s.start_s;
    js["end_s"] = s.end_s;
    js["confidence"] = s.segment.confidence;
    js["limb"] = s.segment.limb;
    if (s.segment.type >= 0) {
      js["type"] = s.segment.type;
      js["type_similarity"] = s.segment.type_similarity;
    }
    if (s.segment.has_effort) {
      for (int f = 0; f < kEffortFactorCount; ++f) {
        const EffortFactor factor = static_cast<EffortFactor>(f);
        const float* o = &s.segment.effort[static_cast<std::size_t>(f * 3)];
        js["effort"][effort_factor_name(factor)] = {o[0], o[1], o[2]};
        js["elements"][effort_factor_name(factor)] = effort_element_name(factor, winning_element(s.segment, factor));
      }
    }
    j["segments"].push_back(js);
  }
  return j.dump(2) + "\n";
}

void write_segments_file(const std::string& path, const SegmentsFile& file) {
  write_file_atomically(path, segments_to_json(file));
}

namespace {

// Reads a required field of `object` as T; throws with the field's path otherwise.
template <typename T>
T field(const std::string& path, const nlohmann::json& object, const char* name,
        const std::string& where) {
  const auto it = object.find(name);
  if (it == object.end()) throw InputError::in_file(path, where + ": missing field '" + name + "'");
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError::in_file(path, where + ": field '" + name + "' has the wrong type");
  }
}

}  // namespace

SegmentsFile read_segments_file(const std::string& path) {
  const std::string text = read_file_bytes(path, std::size_t(1) << 28);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError::in_file(path, "not a JSON object");
  if (j.value("format", std::string()) != kFormat) {
    throw InputError::in_file(path, std::string("not a segments file (expected \"format\": \"") +
                                        kFormat + "\")");
  }
  const int version = field<int>(path, j, "version", "file");
  if (version != kVersion) {
    throw InputError::in_file(path, "segments file version " + std::to_string(version) +
                                        " (this build reads version " + std::to_string(kVersion) + ")");
  }
  SegmentsFile file;
  file.take = field<std::string>(path, j, "take", "file");
  file.native_fps = field<double>(path, j, "native_fps", "file");
  file.native_frames = field<int>(path, j, "native_frames", "file");
  file.classifier_fps = field<double>(path, j, "classifier_fps", "file");
  file.method = field<std::string>(path, j, "method", "file");
  if (!(file.native_fps > 0.0) || !(file.classifier_fps > 0.0) || file.native_frames <= 0) {
    throw InputError::in_file(path, "native_fps, classifier_fps and native_frames must be positive");
  }
  if (j.contains("parameters") && j["parameters"].is_object()) {
    for (auto it = j["parameters"].begin(); it != j["parameters"].end(); ++it) {
      if (it.value().is_number()) file.parameters[it.key()] = it.value().get<double>();
    }
  }
  const auto segments = j.find("segments");
  if (segments == j.end() || !segments->is_array()) {
    throw InputError::in_file(path, "missing array 'segments'");
  }
  for (std::size_t k = 0; k < segments->size(); ++k) {
    const nlohmann::json& js = (*segments)[k];
    const std::string where = "segment " + std::to_string(k + 1);
    if (!js.is_object()) throw InputError::in_file(path, where + ": not an object");
    StoredSegment s;
    s.id = field<int>(path, js, "id", where);
    s.start_frame = field<int>(path, js, "start_frame", where);
    s.end_frame = field<int>(path, js, "end_frame", where);
    s.start_s = field<double>(path, js, "start_s", where);
    s.end_s = field<double>(path, js, "end_s", where);
    s.segment.confidence = field<double>(path, js, "confidence", where);
    s.segment.limb = field<std::string>(path, js, "limb", where);
    if (js.contains("type")) {  // optional: motion types (motion_types.h)
      s.segment.type = field<int>(path, js, "type", where);
      s.segment.type_similarity = field<double>(path, js, "type_similarity", where);
      if (s.segment.type < 0 || !(s.segment.type_similarity >= 0.0 && s.segment.type_similarity <= 1.0)) {
        throw InputError::in_file(path, where + ": type must be >= 0 and type_similarity in [0, 1]");
      }
    }
    s.segment.start_frame30 = static_cast<int>(std::lround(s.start_s * file.classifier_fps));
    s.segment.end_frame30 = static_cast<int>(std::lround(s.end_s * file.classifier_fps));
    if (js.contains("effort")) {
      s.segment.has_effort = true;
      for (int f = 0; f < kEffortFactorCount; ++f) {
        const char* name = effort_factor_name(static_cast<EffortFactor>(f));
        const auto o = field<std::vector<float>>(path, js["effort"], name, where + " effort");
        if (o.size() != 3) throw InputError::in_file(path, where + ": effort." + name + " needs 3 values");
        for (int e = 0; e < 3; ++e) s.segment.effort[static_cast<std::size_t>(f * 3 + e)] = o[static_cast<std::size_t>(e)];
      }
    }
    if (!std::isfinite(s.start_s) || !std::isfinite(s.end_s) || !std::isfinite(s.segment.confidence)) {
      throw InputError::in_file(path, where + ": non-finite time or confidence");
    }
    file.segments.push_back(s);
  }
  return file;
}

}  // namespace labanseg
