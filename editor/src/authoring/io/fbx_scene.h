// An FBX file opened with Assimp, and what its GlobalSettings say about units, axes and rate.
// Private to the io concern: fbx_loader.cpp turns it into a Take.
//
// What is checked before Assimp sees the bytes (Assimp 5.2 is not hardened against every
// malformed file, so the cheap checks come first):
// - the size (kFbxMaxBytes);
// - the header: binary "Kaydara FBX Binary  \0" with a version 7000..7999 (FBX 2011..2020), or
//   ASCII text whose FBXVersion, when it states one, is 7000..7999. FBX 6.x and older, and
//   anything that is neither, are refused with the version found.
// - the object connections: a cycle (an object its own ancestor) is refused with the byte offset
//   of the connection that closes it (fbx_connections.h; Assimp would recurse until the stack
//   overflows).
// - Assimp itself: the file is read in a forked child process first (isolated_call.h). If Assimp
//   refuses it there (its message), crashes (the signal) or runs past fbx_read_deadline_s, the
//   file is refused with what happened; only a read that succeeded is repeated in this process.
// Import settings: pivots preserved (each pre/post-rotation, pivot and offset becomes a helper
// node "<name>_$AssimpFbx$_<part>", see fbx_loader.cpp for how they are folded back), empty
// animation curves kept (a bone whose curves equal its rest pose still counts as animated),
// materials, textures, cameras and lights not read. No post-processing step runs.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>

struct aiScene;
namespace Assimp {
class Importer;
}

namespace labanseg {

// Larger files are refused before parsing (Assimp holds the whole file and its DOM in memory).
constexpr std::size_t kFbxMaxBytes = std::size_t(512) << 20;  // 512 MiB

// How long Assimp may take to read a file of `bytes` before it counts as hung, seconds: 5 s,
// plus 0.5 s per MiB (Assimp read an 18.5 MiB Blender export in 0.65 s, about 28 MiB/s,
// docs/fbx.md; 261 s at kFbxMaxBytes).
inline double fbx_read_deadline_s(std::size_t bytes) {
  return 5.0 + 0.5 * static_cast<double>(bytes) / (1 << 20);
}

// The file's coordinate conventions, mapped onto the take's (take.h: Y up, right-handed,
// metres). A point p in file units and axes is metres_per_unit * axes * p in the take.
struct FbxConventions {
  double metres_per_unit = 0.01;  // UnitScaleFactor (centimetres per unit) / 100
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // rows: the file's coord, up, front axes
  bool mirrored = false;    // the file's axis system is left-handed (det -1)
  std::string description;  // "Z up, centimetres", for the take's notes
};

class FbxScene {
 public:
  // Parses `bytes`; throws InputError naming `path` on anything Assimp or the checks above reject.
  FbxScene(const std::string& bytes, const std::string& path);
  ~FbxScene();
  FbxScene(const FbxScene&) = delete;
  FbxScene& operator=(const FbxScene&) = delete;

  const aiScene& scene() const { return *scene_; }
  bool binary() const { return binary_; }
  int version() const { return version_; }  // 7400 for FBX 7.4 (0 when an ASCII file omits it)
  const FbxConventions& conventions() const { return conventions_; }
  // The stack's frame rate (GlobalSettings TimeMode, or CustomFrameRate), frames per second;
  // 0 when the file states none (TimeMode "default").
  double stated_fps() const { return stated_fps_; }

 private:
  std::unique_ptr<Assimp::Importer> importer_;
  const aiScene* scene_ = nullptr;
  bool binary_ = false;
  int version_ = 0;
  FbxConventions conventions_;
  double stated_fps_ = 0.0;
};

}  // namespace labanseg
