// The K-NN vote and the χ² distance (recognize.h): plain C++, built with or without PCL.
#include <algorithm>
#include <chrono>
#include <map>

#include "vantage/perception/recognize.h"

namespace vantage {

double chiSquare(const float* a, const float* b, int n) {
  double r = 0;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(a[i]) + b[i];
    if (s > 0) r += (static_cast<double>(a[i]) - b[i]) * (static_cast<double>(a[i]) - b[i]) / s;
  }
  return r;
}

Classification voteNeighbours(const std::vector<Neighbour>& nn,
                              const std::vector<std::string>& classes, double unknown_distance) {
  Classification c;
  c.k = static_cast<int>(nn.size());
  if (nn.empty()) {
    c.cls = "unknown";
    c.unknown = true;
    return c;
  }
  c.nearest_distance = nn.front().distance;
  // Votes per label, and the rank of each label's nearest neighbour (ties go to the nearer).
  std::map<int32_t, std::pair<int, size_t>> votes;
  for (size_t r = 0; r < nn.size(); ++r) {
    auto [it, fresh] = votes.try_emplace(nn[r].label, 0, r);
    ++it->second.first;
  }
  std::vector<std::pair<int32_t, std::pair<int, size_t>>> order(votes.begin(), votes.end());
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.second.first != b.second.first ? a.second.first > b.second.first
                                            : a.second.second < b.second.second;
  });
  for (const auto& [label, v] : order)
    c.votes_by_class.emplace_back(
        label >= 0 && static_cast<size_t>(label) < classes.size() ? classes[label] : "?", v.first);
  c.label = order.front().first;
  c.votes = order.front().second.first;
  c.cls = c.votes_by_class.front().first;
  if (unknown_distance > 0 && c.nearest_distance > unknown_distance) {
    c.unknown = true;
    c.cls = "unknown";
  }
  return c;
}

std::vector<RecognizedCluster> classifyClusters(const PointCloud& cloud,
                                                const TabletopSegmentation& s,
                                                const ModelStore& store, int k,
                                                double unknown_distance,
                                                std::map<std::string, double>* seconds) {
  using Clock = std::chrono::steady_clock;
  if (k <= 0) k = store.info().k;
  double describe_s = 0, match_s = 0;
  std::vector<RecognizedCluster> out(s.clusters.size());
  for (size_t i = 0; i < s.clusters.size(); ++i) {
    RecognizedCluster& r = out[i];
    const auto& cluster = s.clusters[i];
    r.centroid = centroidOf(cloud, cluster);
    r.points = static_cast<int64_t>(cluster.size());
    r.support = s.cluster_support.empty() ? 0 : s.cluster_support[i];
    const auto t0 = Clock::now();
    const std::vector<float> sig = vfhSignature(cloud, cluster, store.info().descriptor);
    const auto t1 = Clock::now();
    describe_s += std::chrono::duration<double>(t1 - t0).count();
    r.has_signature = !sig.empty();
    if (r.has_signature) {
      r.classification = store.classify(sig.data(), k, unknown_distance);
      match_s += std::chrono::duration<double>(Clock::now() - t1).count();
    } else {
      r.classification.cls = "unknown";
      r.classification.unknown = true;
    }
  }
  if (seconds) {
    (*seconds)["describe"] += describe_s;
    (*seconds)["match"] += match_s;
  }
  return out;
}

}  // namespace vantage
