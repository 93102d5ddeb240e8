#include "scene/imaging/descriptor_index.hpp"

#include <opencv2/flann/dist.h>
#include <opencv2/flann/kdtree_index.h>
#include <opencv2/flann/random.h>
#include <cstdio>
#include <cstring>
#include <opencv2/core/version.hpp>

namespace ksmc::scene {
namespace {

using Tree = cvflann::KDTreeIndex<cvflann::L2<float>>;

constexpr char kMagic[8] = {'f', 'l', 'a', 'n', 'n', '-', 'k', 'd'};
/// A saved KD-tree node: {int divfeat; float divval; Node* child1; Node* child2} (kdtree_index.h).
constexpr std::size_t kNode = 2 * sizeof(int) + 2 * sizeof(void*);

/// What a saved index must have been made by: FLANN's node layout is OpenCV's and the pointer
/// size's.
struct Header {
  char magic[8];
  char opencv[16];
  std::uint32_t pointer_bytes;
  std::uint32_t trees;
  std::uint64_t rows;
  std::uint64_t checksum;  // FNV-1a of the trees' bytes
};

Header expected_header() {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  std::strncpy(h.opencv, CV_VERSION, sizeof h.opencv - 1);
  h.pointer_bytes = sizeof(void*);
  return h;
}

std::uint64_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

/// FLANN's saved trees (kdtree_index.h saveIndex): an int, the tree count, then every tree's nodes
/// in preorder, each {int divfeat; float divval; Node* child1; Node* child2}, a leaf (both
/// children null) per descriptor whose divfeat is the descriptor's row, every other node with two
/// children and a dimension as divfeat. True when `bytes` is exactly that for `rows` descriptors
/// of `dims` dimensions: then a search cannot read outside the descriptors.
bool valid_trees(const unsigned char* bytes, std::size_t n, std::uint64_t rows, int dims,
                 std::uint32_t trees) {
  if (rows == 0 || n != sizeof(int) + trees * (2 * rows - 1) * kNode) return false;
  int count = 0;
  std::memcpy(&count, bytes, sizeof count);
  if (count != static_cast<int>(trees)) return false;
  std::size_t at = sizeof(int);
  for (std::uint32_t t = 0; t < trees; ++t) {
    std::uint64_t leaves = 0;
    std::size_t open = 1;  // subtrees still to read in this tree
    while (open > 0) {
      if (at + kNode > n) return false;
      int divfeat = 0;
      void* child[2] = {nullptr, nullptr};
      std::memcpy(&divfeat, bytes + at, sizeof divfeat);
      std::memcpy(child, bytes + at + 2 * sizeof(int), sizeof child);
      at += kNode;
      --open;
      if (child[0] == nullptr && child[1] == nullptr) {
        if (divfeat < 0 || static_cast<std::uint64_t>(divfeat) >= rows) return false;
        ++leaves;
      } else {
        if (child[0] == nullptr || child[1] == nullptr || divfeat < 0 || divfeat >= dims)
          return false;
        open += 2;
      }
    }
    if (leaves != rows) return false;
  }
  return at == n;
}

cvflann::Matrix<float> flann_matrix(const cv::Mat& m) {
  return {const_cast<float*>(m.ptr<float>()), static_cast<std::size_t>(m.rows),
          static_cast<std::size_t>(m.cols)};
}

}  // namespace

struct DescriptorIndex::Impl {
  explicit Impl(const cv::Mat& descriptors, int trees)
      : tree(flann_matrix(descriptors), cvflann::KDTreeIndexParams(trees)) {}
  Tree tree;
};

DescriptorIndex::DescriptorIndex(cv::Mat descriptors, std::unique_ptr<Impl> impl, int trees)
    : descriptors_(std::move(descriptors)), impl_(std::move(impl)), trees_(trees) {}

DescriptorIndex::DescriptorIndex(cv::Mat descriptors, int trees, std::uint64_t seed)
    : descriptors_(descriptors.isContinuous() ? std::move(descriptors) : descriptors.clone()),
      impl_(std::make_unique<Impl>(descriptors_, trees)),
      trees_(trees) {
  // FLANN draws the trees' shuffles from cv::theRNG() and their split dimensions with rand().
  cvflann::seed_random(static_cast<unsigned>(seed));
  impl_->tree.buildIndex();
}

DescriptorIndex::~DescriptorIndex() = default;

std::vector<unsigned char> DescriptorIndex::save() const {
  char* buf = nullptr;
  std::size_t size = 0;
  FILE* f = open_memstream(&buf, &size);
  if (f == nullptr) return {};
  impl_->tree.saveIndex(f);
  std::fclose(f);
  // The nodes' child pointers are addresses of this process and a leaf's split value is never
  // set: written as 1 (a child) or 0 (none), and 0, all FLANN reads of them, so that the same
  // database gives the same bytes.
  for (std::size_t at = sizeof(int); at + kNode <= size; at += kNode) {
    unsigned char* node = reinterpret_cast<unsigned char*>(buf) + at;
    void* child[2] = {nullptr, nullptr};
    std::memcpy(child, node + 2 * sizeof(int), sizeof child);
    const std::uintptr_t flags[2] = {child[0] != nullptr ? 1U : 0U, child[1] != nullptr ? 1U : 0U};
    std::memcpy(node + 2 * sizeof(int), flags, sizeof flags);
    if (flags[0] == 0 && flags[1] == 0) std::memset(node + sizeof(int), 0, sizeof(float));
  }
  Header h = expected_header();
  h.trees = static_cast<std::uint32_t>(trees_);
  h.rows = static_cast<std::uint64_t>(descriptors_.rows);
  h.checksum = fnv1a(reinterpret_cast<const unsigned char*>(buf), size);
  std::vector<unsigned char> out(sizeof h + size);
  std::memcpy(out.data(), &h, sizeof h);
  std::memcpy(out.data() + sizeof h, buf, size);
  std::free(buf);  // NOLINT(cppcoreguidelines-no-malloc): open_memstream's buffer
  return out;
}

std::unique_ptr<DescriptorIndex> DescriptorIndex::load(cv::Mat descriptors,
                                                       const std::vector<unsigned char>& saved) {
  if (saved.size() <= sizeof(Header) || descriptors.empty() || descriptors.type() != CV_32F)
    return nullptr;
  if (!descriptors.isContinuous()) descriptors = descriptors.clone();
  Header h{};
  std::memcpy(&h, saved.data(), sizeof h);
  const Header want = expected_header();
  const unsigned char* trees = saved.data() + sizeof h;
  const std::size_t n = saved.size() - sizeof h;
  if (std::memcmp(h.magic, want.magic, sizeof h.magic) != 0 ||
      std::memcmp(h.opencv, want.opencv, sizeof h.opencv) != 0 ||
      h.pointer_bytes != want.pointer_bytes || h.trees < 1 || h.trees > 64 ||
      h.rows != static_cast<std::uint64_t>(descriptors.rows) || h.checksum != fnv1a(trees, n) ||
      !valid_trees(trees, n, h.rows, descriptors.cols, h.trees))
    return nullptr;
  auto impl = std::make_unique<Impl>(descriptors, static_cast<int>(h.trees));
  FILE* f = fmemopen(const_cast<unsigned char*>(trees), n, "rb");
  if (f == nullptr) return nullptr;
  try {
    impl->tree.loadIndex(f);
  } catch (const std::exception&) {
    std::fclose(f);
    return nullptr;
  }
  std::fclose(f);
  std::unique_ptr<DescriptorIndex> index(
      new DescriptorIndex(std::move(descriptors), std::move(impl), static_cast<int>(h.trees)));
  // A last check that these trees index these descriptors: sampled rows find themselves.
  const int rows = index->descriptors_.rows;
  cv::Mat probe;
  for (int i = 0; i < 8; ++i) probe.push_back(index->descriptors_.row(i * (rows - 1) / 7));
  cv::Mat idx, dist;
  index->knn_search(probe, 1, 64, idx, dist);
  for (int i = 0; i < probe.rows; ++i)
    if (idx.at<int>(i, 0) < 0 || dist.at<float>(i, 0) != 0.0F) return nullptr;
  return index;
}

void DescriptorIndex::knn_search(const cv::Mat& queries, int k, int checks, cv::Mat& indices,
                                 cv::Mat& dists) const {
  indices.create(queries.rows, k, CV_32S);
  dists.create(queries.rows, k, CV_32F);
  if (queries.empty()) return;
  cv::Mat q = queries.isContinuous() && queries.type() == CV_32F ? queries : cv::Mat();
  if (q.empty()) queries.convertTo(q, CV_32F);
  if (!q.isContinuous()) q = q.clone();
  cvflann::Matrix<int> ind(indices.ptr<int>(), static_cast<std::size_t>(queries.rows),
                           static_cast<std::size_t>(k));
  cvflann::Matrix<float> dis(dists.ptr<float>(), static_cast<std::size_t>(queries.rows),
                             static_cast<std::size_t>(k));
  impl_->tree.knnSearch(flann_matrix(q), ind, dis, k, cvflann::SearchParams(checks));
}

cv::Mat database_descriptors(const ObjectDb& db) {
  cv::Mat all;
  for (const auto& o : db.objects)
    if (o.num_keypoints() > 0) all.push_back(o.descriptors);
  return all;
}

void add_saved_index(ObjectDb& db, int trees, std::uint64_t seed) {
  db.saved_index.clear();
  const cv::Mat all = database_descriptors(db);
  if (all.rows < 2) return;
  db.saved_index = DescriptorIndex(all, trees, seed).save();
}

}  // namespace ksmc::scene
