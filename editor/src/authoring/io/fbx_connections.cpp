#include "fbx_connections.h"

#include <charconv>
#include <cstring>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace labanseg {
namespace {

constexpr std::size_t kBinaryFirstRecord = 27;  // after the binary header
constexpr int kWideRecordsFrom = 7500;          // FBX 7.5: 64-bit record offsets and counts

bool is_object_link(std::string_view kind) {
  return kind == "OO" || kind == "OP";
}

// ASCII: the lines `C: "OO",child,parent` (or "OP", then a property name) of `Connections: {`.
std::vector<FbxConnection> ascii_connections(const std::string& bytes) {
  std::vector<FbxConnection> out;
  const std::string_view text(bytes);
  std::size_t at = text.find("\nConnections:");
  if (at == std::string_view::npos) return out;
  const std::size_t section_end = text.find("\n}", at + 1);
  const std::string_view section = text.substr(0, section_end == std::string_view::npos ? text.size() : section_end);
  for (at = section.find('\n', at + 1); at != std::string_view::npos && at < section.size(); at = section.find('\n', at + 1)) {
    std::size_t p = section.find_first_not_of(" \t", at + 1);
    if (p == std::string_view::npos || section.compare(p, 3, "C: ") != 0) continue;
    const std::size_t line_end = std::min(section.find('\n', p), section.size());
    const std::string_view line = section.substr(p + 3, line_end - p - 3);
    const std::size_t open = line.find('"'), close = line.find('"', open + 1);
    if (open == std::string_view::npos || close == std::string_view::npos) continue;
    if (!is_object_link(line.substr(open + 1, close - open - 1))) continue;
    FbxConnection c;
    c.offset = p;
    const char* q = line.data() + close + 1;
    const char* end = line.data() + line.size();
    std::int64_t* ids[2] = {&c.child, &c.parent};
    bool ok = true;
    for (std::int64_t* id : ids) {
      while (q < end && (*q == ',' || *q == ' ')) ++q;
      const std::from_chars_result r = std::from_chars(q, end, *id);
      ok = ok && r.ec == std::errc();
      q = r.ptr;
    }
    if (ok) out.push_back(c);
  }
  return out;
}

// A little-endian reader over the file that fails (and stays failed) past its end.
struct Reader {
  const std::string& bytes;
  std::size_t pos;
  bool ok = true;
  std::uint64_t uint(int width) {
    if (!ok || pos + static_cast<std::size_t>(width) > bytes.size()) return ok = false, 0;
    std::uint64_t v = 0;
    for (int i = width - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[pos + static_cast<std::size_t>(i)]);
    pos += static_cast<std::size_t>(width);
    return v;
  }
};

// One node record's header: where it ends, where its properties start and where its children
// start (binary FBX 7.x). False at a null record or a malformed one.
struct Record {
  std::size_t start = 0, end = 0, properties = 0, children = 0, property_count = 0;
  std::string_view name;
};
bool read_record(const std::string& bytes, std::size_t at, int version, Record& r) {
  Reader in{bytes, at};
  const int width = version >= kWideRecordsFrom ? 8 : 4;
  const std::uint64_t end = in.uint(width), count = in.uint(width), list_bytes = in.uint(width);
  const std::uint64_t name_bytes = in.uint(1);
  if (!in.ok || end == 0 || end > bytes.size() || end <= at || in.pos + name_bytes > end) return false;
  r.start = at;
  r.end = static_cast<std::size_t>(end);
  r.name = std::string_view(bytes).substr(in.pos, static_cast<std::size_t>(name_bytes));
  r.properties = in.pos + static_cast<std::size_t>(name_bytes);
  if (list_bytes > r.end - r.properties) return false;
  r.children = r.properties + static_cast<std::size_t>(list_bytes);
  r.property_count = static_cast<std::size_t>(count);
  return true;
}

// A "C" record's connection when its properties are S "OO"/"OP", then two ids (L, or I).
bool binary_connection(const std::string& bytes, const Record& r, FbxConnection& c) {
  if (r.property_count < 3) return false;
  Reader in{bytes, r.properties};
  if (in.uint(1) != 'S') return false;
  const std::uint64_t length = in.uint(4);
  if (!in.ok || length > r.children - in.pos) return false;
  if (!is_object_link(std::string_view(bytes).substr(in.pos, static_cast<std::size_t>(length)))) return false;
  in.pos += static_cast<std::size_t>(length);
  std::int64_t* ids[2] = {&c.child, &c.parent};
  for (std::int64_t* id : ids) {
    const std::uint64_t type = in.uint(1);
    if (type == 'L') *id = static_cast<std::int64_t>(in.uint(8));
    else if (type == 'I') *id = static_cast<std::int32_t>(in.uint(4));
    else return false;
  }
  c.offset = r.start;
  return in.ok && in.pos <= r.children;
}

std::vector<FbxConnection> binary_connections(const std::string& bytes, int version) {
  std::vector<FbxConnection> out;
  Record top;
  for (std::size_t at = kBinaryFirstRecord; read_record(bytes, at, version, top); at = top.end) {
    if (top.name != "Connections") continue;
    Record child;
    for (std::size_t c = top.children; c < top.end && read_record(bytes, c, version, child); c = child.end) {
      FbxConnection link;
      if (child.name == "C" && binary_connection(bytes, child, link)) out.push_back(link);
    }
    break;
  }
  return out;
}

}  // namespace

std::vector<FbxConnection> fbx_connections(const std::string& bytes, bool binary, int version) {
  return binary ? binary_connections(bytes, version) : ascii_connections(bytes);
}

const FbxConnection* fbx_connection_cycle(const std::vector<FbxConnection>& connections) {
  // Objects as indices, each with its outgoing links (child -> parent) as connection indices.
  std::unordered_map<std::int64_t, std::size_t> index;
  auto node = [&](std::int64_t id) { return index.emplace(id, index.size()).first->second; };
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t k = 0; k < connections.size(); ++k) {
    const std::size_t from = node(connections[k].child);
    node(connections[k].parent);
    if (out.size() < index.size()) out.resize(index.size());
    out[from].push_back(k);
  }
  out.resize(index.size());
  // Depth-first search without recursion (a long chain of parents must not overflow our stack
  // either): a link to an object on the current path closes a cycle.
  enum : char { kUnseen, kOnPath, kDone };
  std::vector<char> state(index.size(), kUnseen);
  std::vector<std::pair<std::size_t, std::size_t>> path;  // object, next link to follow
  for (std::size_t root = 0; root < index.size(); ++root) {
    if (state[root] != kUnseen) continue;
    state[root] = kOnPath;
    path.emplace_back(root, 0);
    while (!path.empty()) {
      auto& [object, next] = path.back();
      if (next == out[object].size()) {
        state[object] = kDone;
        path.pop_back();
        continue;
      }
      const std::size_t k = out[object][next++];
      const std::size_t to = index.at(connections[k].parent);
      if (state[to] == kOnPath) return &connections[k];
      if (state[to] == kUnseen) {
        state[to] = kOnPath;
        path.emplace_back(to, 0);
      }
    }
  }
  return nullptr;
}

}  // namespace labanseg
