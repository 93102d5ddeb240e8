#pragma once
/// The nearest-neighbour index over a database's SIFT descriptors (FLANN's randomised KD-trees,
/// as cv::flann::Index builds them): built at detection time, or built once by `scene model`
/// and stored in a binary database (`.ksdb`), since building it took a third of the detection's
/// time for a database of rendered views (docs/scene-detect.md "Object database").

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "scene/imaging/object_db.hpp"

namespace ksmc::scene {

class DescriptorIndex {
 public:
  /// Builds `trees` KD-trees over the rows of `descriptors` (CV_32F, N x 128; the index refers
  /// to it, so it must outlive the index), seeded.
  DescriptorIndex(cv::Mat descriptors, int trees, std::uint64_t seed);
  /// Loads the trees saved by save() for the same descriptors; nullptr when `saved` was made by
  /// another build of FLANN, for another number of descriptors, is damaged (its checksum), is
  /// not a tree of one leaf per descriptor (so that no search reads outside them), or its trees
  /// do not find sampled descriptors of `descriptors`.
  [[nodiscard]] static std::unique_ptr<DescriptorIndex> load(
      cv::Mat descriptors, const std::vector<unsigned char>& saved);
  ~DescriptorIndex();
  DescriptorIndex(const DescriptorIndex&) = delete;
  DescriptorIndex& operator=(const DescriptorIndex&) = delete;

  /// The trees, with a header (FLANN's build, the descriptor count, a checksum).
  [[nodiscard]] std::vector<unsigned char> save() const;
  /// The k nearest rows of every query (rows of a CV_32F matrix), visiting `checks` leaves:
  /// indices (CV_32S) and squared L2 distances (CV_32F), each queries.rows x k.
  void knn_search(const cv::Mat& queries, int k, int checks, cv::Mat& indices,
                  cv::Mat& dists) const;
  [[nodiscard]] int trees() const { return trees_; }

 private:
  struct Impl;
  DescriptorIndex(cv::Mat descriptors, std::unique_ptr<Impl> impl, int trees);
  cv::Mat descriptors_;
  std::unique_ptr<Impl> impl_;
  int trees_ = 0;
};

/// The descriptors of every object of `db` in order as one matrix: the rows an index of the
/// database refers to.
[[nodiscard]] cv::Mat database_descriptors(const ObjectDb& db);

/// Builds the index of the database's descriptors (`trees`, seeded) into db.saved_index.
void add_saved_index(ObjectDb& db, int trees, std::uint64_t seed);

}  // namespace ksmc::scene
