// libFuzzer target for the binary object database (scene/imaging/object_db_binary.hpp,
// docs/scene-detect.md "Object database"): reading never crashes and every error names the file;
// the saved descriptor index of what reads is either refused or searchable without reading
// outside the descriptors (DescriptorIndex::load walks its trees first).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz/fuzz_common.hpp"
#include "scene/imaging/descriptor_index.hpp"
#include "scene/imaging/image_io.hpp"
#include "scene/imaging/object_db_binary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ksmc::scene;
  using ksmc::fuzz::check;
  const std::string name = ksmc::fuzz::kFuzzName;
  ObjectDb db;
  try {
    db = detail::parse_binary_object_db(
        std::vector<char>(reinterpret_cast<const char*>(data),
                          reinterpret_cast<const char*>(data) + size),
        name, /*textures=*/true);
  } catch (const ImagingError& e) {
    check(std::string(e.what()).rfind(name, 0) == 0);  // located: starts with the file
    return 0;
  }
  for (const auto& o : db.objects) {
    check(o.points.rows == o.num_keypoints() && o.faces.rows == o.num_keypoints());
    check(o.descriptors.rows == o.num_keypoints());
  }
  const cv::Mat all = database_descriptors(db);
  const auto index = DescriptorIndex::load(all, db.saved_index);
  if (index != nullptr) {
    cv::Mat idx, dist;
    index->knn_search(all.rowRange(0, std::min(all.rows, 4)), 2, 16, idx, dist);
    for (int i = 0; i < idx.rows * idx.cols; ++i)
      check(idx.ptr<int>()[i] >= -1 && idx.ptr<int>()[i] < all.rows);
  }
  return 0;
}
