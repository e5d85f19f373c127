// FbxScene: Assimp 5.2 (Debian's shared library) behind the checks listed in fbx_scene.h.
#include "fbx_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include <assimp/config.h>
#include <assimp/scene.h>  // with metadata.h, which does not compile on its own
#include <assimp/Importer.hpp>

#include "fbx_connections.h"
#include "isolated_call.h"
#include "labanseg/authoring/io/input_error.h"

// Debian's Assimp 5.2 is built with its assertions on, and a failed one aborts the process (a
// hostile FBX reached FBXConverter.cpp's ai_assert(false), found by tests/fuzz/fuzz_fbx.cpp).
// This definition takes the place of the library's: a failed assertion becomes the import
// error (an exception) Assimp's ReadFile already catches, so the file is refused with a message.
namespace Assimp {
void aiAssertViolation(const char* failed_expression, const char* file, int line) {
  throw std::runtime_error(std::string("internal check failed (") + failed_expression + " at " + file + ":" +
                           std::to_string(line) + ")");
}
}  // namespace Assimp

namespace labanseg {
namespace {

constexpr char kBinaryMagic[] = "Kaydara FBX Binary  ";  // then NUL, 0x1A, 0x00, uint32 version
constexpr std::size_t kBinaryHeaderBytes = 27;
constexpr int kFirstVersion = 7000, kLastVersion = 7999;  // FBX 7.x: 2011 .. 2020
constexpr std::size_t kAsciiProbeBytes = 1 << 16;         // where FBXHeaderExtension must appear

bool version_supported(int version) {
  return version >= kFirstVersion && version <= kLastVersion;
}

std::string version_text(int version) {
  char text[32];
  std::snprintf(text, sizeof text, "%d.%d", version / 1000, version % 1000 / 100);
  return text;
}

// Version of an ASCII file ("FBXVersion: 7400" in FBXHeaderExtension), 0 when not stated.
int ascii_version(const std::string& bytes) {
  const std::string_view head(bytes.data(), std::min(bytes.size(), kAsciiProbeBytes));
  const std::size_t at = head.find("FBXVersion:");
  if (at == std::string_view::npos) return 0;
  int version = 0;
  for (std::size_t i = at + 11; i < head.size() && i < at + 24; ++i) {
    const char c = head[i];
    if (c == ' ' || c == '\t') {
      if (version) break;
      continue;
    }
    if (c < '0' || c > '9' || version > 100000) break;
    version = version * 10 + (c - '0');
  }
  return version;
}

// A number from the scene's metadata whatever its stored type; `fallback` when absent.
double metadata_number(const aiScene& scene, const char* key, double fallback) {
  if (scene.mMetaData == nullptr) return fallback;
  const aiMetadata& m = *scene.mMetaData;
  for (unsigned i = 0; i < m.mNumProperties; ++i) {
    if (std::strcmp(m.mKeys[i].C_Str(), key) != 0 || m.mValues[i].mData == nullptr) continue;
    const void* data = m.mValues[i].mData;
    switch (m.mValues[i].mType) {
      case AI_INT32:
        return *static_cast<const std::int32_t*>(data);
      case AI_UINT64:
        return static_cast<double>(*static_cast<const std::uint64_t*>(data));
      case AI_FLOAT:
        return *static_cast<const float*>(data);
      case AI_DOUBLE:
        return *static_cast<const double*>(data);
      default:
        return fallback;
    }
  }
  return fallback;
}

// GlobalSettings' UpAxis / FrontAxis / CoordAxis (0 = x, 1 = y, 2 = z) with their signs (+-1),
// as rows of the matrix taking file axes to the take's: take x = coord, y = up, z = front.
// FBX's front axis points from the scene towards the viewer (Maya Y-up: +Z), so a Y-up file
// written by Maya or Blender (axis_forward -Z) maps with the identity.
FbxConventions read_conventions(const aiScene& scene, const std::string& path) {
  FbxConventions c;
  const double unit_cm = metadata_number(scene, "UnitScaleFactor", 1.0);
  if (!std::isfinite(unit_cm) || !(unit_cm > 1e-6) || !(unit_cm < 1e8)) {
    throw InputError::in_file(
        path, "GlobalSettings UnitScaleFactor " + std::to_string(unit_cm) +
                  " is not a length (expected centimetres per unit, e.g. 1 or 100)");
  }
  c.metres_per_unit = unit_cm / 100.0;
  const char* names[3] = {"CoordAxis", "UpAxis", "FrontAxis"};
  const double defaults[3] = {0, 1, 2};  // Maya's Y-up when a file says nothing
  bool used[3] = {false, false, false};
  c.axes.setZero();
  for (int row = 0; row < 3; ++row) {
    const double axis = metadata_number(scene, names[row], defaults[row]);
    const std::string sign_key = std::string(names[row]) + "Sign";
    const double sign = metadata_number(scene, sign_key.c_str(), 1.0);
    const int a = static_cast<int>(axis);
    if (!(axis == a) || a < 0 || a > 2 || used[a] || !(sign == 1.0 || sign == -1.0)) {
      throw InputError::in_file(path, std::string("GlobalSettings axis system is not valid (") +
                                          names[row] + " " + std::to_string(axis) + ", sign " +
                                          std::to_string(sign) + ")");
    }
    used[a] = true;
    c.axes(row, a) = sign;
  }
  c.mirrored = c.axes.determinant() < 0.0;
  const Eigen::Vector3d up = c.axes.row(1).transpose();
  const char* up_name = up.x() != 0 ? "X" : up.y() != 0 ? "Y" : "Z";
  char text[96];
  std::snprintf(text, sizeof text, "%s%s up, %g cm per unit%s", up.sum() < 0 ? "-" : "", up_name,
                unit_cm, c.mirrored ? ", left-handed (mirrored into the take)" : "");
  c.description = text;
  return c;
}

// GlobalSettings TimeMode as frames per second (the FBX SDK's EMode), 0 for "default".
double stated_rate(const aiScene& scene) {
  static const double kRates[] = {0,  120,         100,         60,    50,    48,   30,
                                  30, 29.97002617, 29.97002617, 25,    24,    1000, 23.976,
                                  -1, 96,          72,          59.94, 119.88};
  const double mode = metadata_number(scene, "FrameRate", 0.0);
  const int m = static_cast<int>(mode);
  if (!(mode == m) || m < 0 || m >= static_cast<int>(sizeof kRates / sizeof kRates[0])) return 0.0;
  if (kRates[m] < 0) {  // custom
    const double custom = metadata_number(scene, "CustomFrameRate", 0.0);
    return std::isfinite(custom) && custom > 0.0 && custom <= 10000.0 ? custom : 0.0;
  }
  return kRates[m];
}

// The import settings listed in fbx_scene.h, then the read (nullptr: Assimp's error string says
// why).
const aiScene* read_with_assimp(Assimp::Importer& importer, const std::string& bytes) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_OPTIMIZE_EMPTY_ANIMATION_CURVES, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_MATERIALS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ALL_GEOMETRY_LAYERS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_REMOVE_EMPTY_BONES, false);
  return importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "fbx");
}

// Assimp's error for a file it refused, on one line ("Assimp could not read the file" when it
// gave none).
std::string one_line(std::string message) {
  std::replace(message.begin(), message.end(), '\n', ' ');
  std::replace(message.begin(), message.end(), '\r', ' ');
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? "Assimp could not read the file" : message;
}

// Reads the bytes in a child process first (isolated_call.h): a file Assimp refuses, crashes or
// hangs on is refused from there, so only a read known to succeed runs in this process (and
// Assimp's leaks on the way out of a failed read stay in the child).
void read_in_child_first(const std::string& bytes, const std::string& path, bool binary) {
  const double deadline_s = fbx_read_deadline_s(bytes.size());
  const IsolatedOutcome child = call_isolated(
      [&bytes](std::string& message) {
        Assimp::Importer importer;
        if (read_with_assimp(importer, bytes) != nullptr) return true;
        message = importer.GetErrorString();
        return false;
      },
      deadline_s);
  const std::string kind = binary ? "FBX binary: " : "FBX ASCII: ";
  switch (child.kind) {
    case IsolatedOutcome::Kind::kFinished:
      if (child.value) return;
      throw InputError::in_file(path, kind + one_line(child.message));
    case IsolatedOutcome::Kind::kCrashed:
      throw InputError::in_file(path, kind + "Assimp crashed reading the file (" + child.detail +
                                          "); it is corrupt or holds something Assimp 5.2 "
                                          "cannot read");
    case IsolatedOutcome::Kind::kTimedOut: {
      char text[160];
      std::snprintf(text, sizeof text,
                    "Assimp did not finish reading the file within %.1f s (the limit for %.1f "
                    "MiB); it is corrupt or makes Assimp loop",
                    deadline_s, static_cast<double>(bytes.size()) / (1 << 20));
      throw InputError::in_file(path, kind + text);
    }
    case IsolatedOutcome::Kind::kNoChild:
      throw InputError::in_file(path, kind + "could not start the guarded read (" +
                                          child.detail + "); try again with more memory free");
  }
}

}  // namespace

FbxScene::FbxScene(const std::string& bytes, const std::string& path)
    : importer_(std::make_unique<Assimp::Importer>()) {
  if (bytes.size() > kFbxMaxBytes) {
    throw InputError::in_file(path, "file is " + std::to_string(bytes.size()) +
                                        " bytes, larger than the " + std::to_string(kFbxMaxBytes) +
                                        " this FBX reader accepts");
  }
  binary_ = bytes.size() >= 18 && std::memcmp(bytes.data(), kBinaryMagic, 18) == 0;
  if (binary_) {
    if (bytes.size() < kBinaryHeaderBytes + 4) {
      throw InputError::at_byte(path, bytes.size(), "FBX binary file ends inside its header");
    }
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[23 + i]);
    version_ = static_cast<int>(std::min<std::uint32_t>(v, 1u << 30));
    if (!version_supported(version_)) {
      throw InputError::at_byte(path, 23,
                                "FBX binary version " + std::to_string(v) +
                                    " is not supported (this reader takes FBX 7.x)");
    }
  } else {
    const std::string_view head(bytes.data(), std::min(bytes.size(), kAsciiProbeBytes));
    if (head.find("FBXHeaderExtension") == std::string_view::npos) {
      throw InputError::in_file(path,
                                "not an FBX file (no binary FBX header and no FBX ASCII "
                                "FBXHeaderExtension in its first 64 KB)");
    }
    if (std::memchr(bytes.data(), '\0', bytes.size()) != nullptr) {
      throw InputError::in_file(path, "FBX ASCII file holds a NUL byte (corrupt or truncated)");
    }
    version_ = ascii_version(bytes);
    if (version_ != 0 && !version_supported(version_)) {
      throw InputError::in_file(path, "FBX ASCII version " + version_text(version_) + " (" +
                                          std::to_string(version_) +
                                          ") is not supported (this reader takes FBX 7.x)");
    }
  }
  // Assimp follows the connections recursively: a cycle would overflow the stack.
  const std::vector<FbxConnection> connections = fbx_connections(bytes, binary_, version_);
  if (const FbxConnection* c = fbx_connection_cycle(connections)) {
    throw InputError::at_byte(path, c->offset,
                              "FBX connection of object " + std::to_string(c->child) + " to " +
                                  std::to_string(c->parent) +
                                  " closes a cycle (an object would be its own ancestor)");
  }

  read_in_child_first(bytes, path, binary_);
  try {
    scene_ = read_with_assimp(*importer_, bytes);
  } catch (const std::exception& e) {  // Assimp catches its own; this is a second net
    throw InputError::in_file(path, std::string("FBX: ") + e.what());
  }
  if (scene_ == nullptr) {  // the child read it: only a nondeterministic Assimp gets here
    throw InputError::in_file(path, std::string(binary_ ? "FBX binary: " : "FBX ASCII: ") +
                                        one_line(importer_->GetErrorString()));
  }
  if (scene_->mRootNode == nullptr) throw InputError::in_file(path, "FBX file has no node tree");
  conventions_ = read_conventions(*scene_, path);
  stated_fps_ = stated_rate(*scene_);
}

FbxScene::~FbxScene() = default;

}  // namespace labanseg
