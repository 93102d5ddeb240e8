#pragma once
/// The object database as one binary file (`.ksdb`; docs/scene-detect.md "Object database"):
/// the same content as the FileStorage form, read without parsing YAML or base64, which for a
/// database of rendered views took most of `scene detect`'s start.
///
/// Layout (little-endian): the magic "ksmc-odb", uint32 version (kObjectDbVersion), uint32
/// object count; per object: name and class (uint32 length, bytes), 3 float64 half extents,
/// uint32 texture count and per texture int32 face, uint32 length and the PNG bytes; uint32
/// keypoint count N, N x 3 float32 points, N int32 faces, N x 128 uint8 descriptors. Then the
/// saved descriptor index (uint64 length, 0 for none, and its bytes; descriptor_index.hpp) and
/// the magic "end-odb\n".

#include <string>
#include <vector>

#include "scene/imaging/object_db.hpp"

namespace ksmc::scene::detail {

/// True when the file starts with the binary form's magic.
[[nodiscard]] bool is_binary_object_db(const std::string& path);
/// Writes `db` to `path` (a new file). Throws ImagingError.
void write_binary_object_db(const ObjectDb& db, const std::string& path);
/// Reads and checks a binary database (lengths against the file's size, faces, the end magic).
/// Throws ImagingError naming the file, the object and the item.
[[nodiscard]] ObjectDb read_binary_object_db(const std::string& path, bool textures);
/// The same for a file's bytes; `path` names them in the errors.
[[nodiscard]] ObjectDb parse_binary_object_db(std::vector<char> bytes, const std::string& path,
                                              bool textures);

}  // namespace ksmc::scene::detail
