// The object connections of an FBX file (the "C" records of its Connections section, "OO" and
// "OP": child object id, parent object id), read from the bytes before Assimp sees them. Assimp
// 5.2 follows them recursively and overflows the stack when they form a cycle (an object its
// own ancestor: `C: "OO",1009,1009`, found by tests/fuzz/fuzz_fbx.cpp). Private to the io
// concern (fbx_scene.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace labanseg {

struct FbxConnection {
  std::int64_t child = 0;
  std::int64_t parent = 0;
  std::size_t offset = 0;  // byte offset of its record in the file
};

// Every "OO" and "OP" connection of an ASCII or binary (FBX 7.x, `version` from the header)
// file, in file order. A structure it cannot follow (a truncated record, a bad length) ends the
// list there: Assimp reports the malformed file itself.
std::vector<FbxConnection> fbx_connections(const std::string& bytes, bool binary, int version);

// A connection that closes a cycle of child -> parent links (the first the depth-first search
// meets, not necessarily the first in file order), or nullptr when they form none.
const FbxConnection* fbx_connection_cycle(const std::vector<FbxConnection>& connections);

}  // namespace labanseg
