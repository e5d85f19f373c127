// From a segments file to the clips `labanseg export` writes: take check, selection, names.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/export/gltf_writer.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {

namespace {
constexpr std::size_t kMaxNameEntries = 1000000;
constexpr std::size_t kMaxNamesFileBytes = std::size_t(64) << 20;

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// A positive decimal id that fits an int, or -1.
int parse_id(const std::string& text) {
  if (text.empty() || text.size() > 9) return -1;
  if (!std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  const int id = std::stoi(text);
  return id >= 1 ? id : -1;
}

std::string base_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}
}  // namespace

void check_segments_match_take(const Take& take, const SegmentsFile& segments,
                               const std::string& segments_path) {
  const std::string theirs = base_name(segments.take), ours = base_name(take.source);
  if (theirs != ours) {
    throw InputError::in_file(segments_path,
                              "was made for take '" + theirs + "', not '" + ours + "'");
  }
  if (segments.native_frames != take.frame_count) {
    throw InputError::in_file(
        segments_path, "was made for a take of " + std::to_string(segments.native_frames) +
                           " native frames; " + ours + " has " + std::to_string(take.frame_count));
  }
  if (std::abs(segments.native_fps - take.fps) > 1e-6 * take.fps) {
    char text[160];
    std::snprintf(text, sizeof(text), "was made for a take at %.6g fps; %s is at %.6g fps",
                  segments.native_fps, ours.c_str(), take.fps);
    throw InputError::in_file(segments_path, text);
  }
}

ClipSelection parse_clip_selection(const std::string& text, const std::string& what) {
  ClipSelection selection;
  if (text == "all") return selection;
  if (text == "non-overlapping") {
    selection.mode = ClipSelection::Mode::kNonOverlapping;
    return selection;
  }
  selection.mode = ClipSelection::Mode::kIds;
  std::set<int> seen;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string item =
        trim(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    const int id = parse_id(item);
    if (id < 0) {
      throw InputError::in_file(
          what, "'" + item + "' is not a segment id (expected all or ids like 3,5,7)");
    }
    if (!seen.insert(id).second) {
      throw InputError::in_file(what, "segment id " + std::to_string(id) + " is listed twice");
    }
    selection.ids.push_back(id);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return selection;
}

std::map<int, std::string> read_clip_names(const std::string& path) {
  const std::string text = read_file_bytes(path, kMaxNamesFileBytes);
  std::map<int, std::string> names;
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      throw InputError::in_file(path,
                                "not valid JSON (expected an object {\"ID\": \"name\", ...})");
    }
    if (j.size() > kMaxNameEntries) throw InputError::in_file(path, "more than 1,000,000 names");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const int id = parse_id(it.key());
      if (id < 0) {
        throw InputError::in_file(path, "key '" + it.key() + "' is not a segment id (1, 2, ...)");
      }
      if (!it.value().is_string()) {
        throw InputError::in_file(path, "the name of segment " + it.key() + " is not a string");
      }
      const std::string name = trim(it.value().get<std::string>());
      if (name.empty()) {
        throw InputError::in_file(path, "the name of segment " + it.key() + " is empty");
      }
      if (!names.emplace(id, name).second) {
        throw InputError::in_file(path, "segment " + std::to_string(id) + " is named twice");
      }
    }
    return names;
  }
  std::size_t begin = 0;
  for (std::int64_t line = 1; begin < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string row = trim(text.substr(begin, end - begin));
    begin = end + 1;
    if (row.empty() || row[0] == '#') continue;
    const std::size_t space = row.find_first_of(" \t");
    const std::string id_text = row.substr(0, space);
    const int id = parse_id(id_text);
    if (id < 0) {
      throw InputError::at_line(path, line,
                                "'" + id_text + "' is not a segment id (expected \"ID NAME\")");
    }
    const std::string name = space == std::string::npos ? "" : trim(row.substr(space));
    if (name.empty()) throw InputError::at_line(path, line, "segment " + id_text + " has no name");
    if (!names.emplace(id, name).second) {
      throw InputError::at_line(path, line, "segment " + id_text + " is named twice");
    }
    if (names.size() > kMaxNameEntries)
      throw InputError::at_line(path, line, "more than 1,000,000 names");
  }
  return names;
}

std::string default_clip_name(const StoredSegment& segment) {
  char id[16];
  std::snprintf(id, sizeof(id), "%02d", segment.id);
  return (segment.segment.limb.empty() ? std::string("clip") : segment.segment.limb) + "_" + id;
}

std::vector<ExportClip> clips_from_segments(const Take& take, const SegmentsFile& segments,
                                            const std::string& segments_path,
                                            const ClipSelection& selection,
                                            const std::map<int, std::string>& names,
                                            const std::string& names_path) {
  check_segments_match_take(take, segments, segments_path);
  std::map<int, const StoredSegment*> by_id;
  for (const StoredSegment& s : segments.segments) {
    if (!by_id.emplace(s.id, &s).second) {
      throw InputError::in_file(segments_path,
                                "segment id " + std::to_string(s.id) + " is used by two segments");
    }
  }
  for (const auto& [id, name] : names) {
    if (by_id.count(id) == 0) {
      throw InputError::in_file(names_path, "names segment " + std::to_string(id) + " ('" + name +
                                                "'), which " + base_name(segments_path) +
                                                " does not have");
    }
  }
  std::vector<const StoredSegment*> chosen;
  if (selection.mode == ClipSelection::Mode::kAll) {
    for (const StoredSegment& s : segments.segments) chosen.push_back(&s);
  } else if (selection.mode == ClipSelection::Mode::kNonOverlapping) {
    std::vector<const StoredSegment*> candidates;
    for (const StoredSegment& s : segments.segments) candidates.push_back(&s);
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const StoredSegment* a, const StoredSegment* b) {
                       if (a->segment.confidence != b->segment.confidence) {
                         return a->segment.confidence > b->segment.confidence;
                       }
                       return a->start_frame < b->start_frame;
                     });
    for (const StoredSegment* s : candidates) {
      // The same rule as validate_export_clips: sharing one boundary frame is not overlapping.
      const bool overlaps = std::any_of(chosen.begin(), chosen.end(), [&](const StoredSegment* c) {
        return s->start_frame < c->end_frame && c->start_frame < s->end_frame;
      });
      if (!overlaps) chosen.push_back(s);
    }
  } else {
    for (int id : selection.ids) {
      const auto it = by_id.find(id);
      if (it == by_id.end()) {
        throw InputError::in_file(
            segments_path, "has no segment " + std::to_string(id) + " (asked for by --accept)");
      }
      chosen.push_back(it->second);
    }
  }
  std::stable_sort(chosen.begin(), chosen.end(),
                   [](const StoredSegment* a, const StoredSegment* b) {
                     return a->start_frame < b->start_frame;
                   });
  std::vector<ExportClip> clips;
  for (const StoredSegment* s : chosen) {
    ExportClip clip;
    const auto named = names.find(s->id);
    clip.name = named != names.end() ? named->second : default_clip_name(*s);
    clip.start_frame = s->start_frame;
    clip.end_frame = s->end_frame;
    clip.segment_id = s->id;
    clip.limb = s->segment.limb;
    clip.confidence = s->segment.confidence;
    clip.has_effort = s->segment.has_effort;
    clip.effort = s->segment.effort;
    clip.type = s->segment.type;
    clips.push_back(clip);
  }
  assign_variations(clips);
  validate_export_clips(take, clips, segments_path);
  return clips;
}

void assign_variations(std::vector<ExportClip>& clips) {
  std::vector<std::size_t> order(clips.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return clips[a].start_frame < clips[b].start_frame; });
  std::map<int, int> seen;  // per type: variations numbered so far
  for (std::size_t i : order) {
    ExportClip& clip = clips[i];
    clip.variation = clip.type >= 0 ? seen[clip.type]++ : -1;
  }
}

std::vector<int> clip_types(const std::vector<ExportClip>& clips) {
  std::vector<int> types;
  for (const ExportClip& clip : clips) types.push_back(clip.type);
  return types;
}

}  // namespace labanseg
