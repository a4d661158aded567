// Place recognition on ICL-NUIM living room 1 (the 211-frame micro cut): the library's
// vocabulary-tree PlaceIndex against its peer, FLANN LSH over all stored descriptors with
// keyframe voting, on the same ORB features in one run. Prints a table and one JSON line.
//
//   vkloco-bench-place [icl_folder [contender]]   (contender: run those whose name has it)
//
// A keyframe is a right answer when it is within 0.3 m and 20 deg of the query's pose.
// The 1000-keyframe index adds 957 distractors to the 43 real keyframes: mirrored views
// of all frames, rotated and rescaled (ORB is not mirror-invariant, so a mirrored room is
// another room with the same textures).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vkloco/error.hpp"
#include "vkloco/io/trajectory.hpp"
#include "vkloco/slam/place_recognition.hpp"

namespace {

using vkloco::slam::Descriptor;
using vkloco::slam::KeyframeId;
using vkloco::slam::PlaceCandidate;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 211;
constexpr int kKeyframeStride = 5;
constexpr std::size_t kLargeIndex = 1000;
constexpr KeyframeId kFirstDistractor = 100000;
constexpr int kNeighbourWindow = 15;  // frames on each side a relocalization query excludes
// A contender this slow on the first setting (43 keyframes) would take many minutes on the
// larger ones.
constexpr double kSlowQueryMs = 100.0;

double mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::vector<Descriptor> orb_descriptors(const cv::Mat& grey) {
  static const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  std::vector<Descriptor> out(static_cast<std::size_t>(descriptors.rows));
  for (int r = 0; r < descriptors.rows; ++r) {
    std::copy_n(descriptors.ptr<std::uint8_t>(r), 32, out[r].begin());
  }
  return out;
}

// A mirrored view, rotated and rescaled by the variant: another room of the same look.
cv::Mat distractor_view(const cv::Mat& grey, int variant) {
  static constexpr double kAngleDeg[] = {0.0, 20.0, -15.0, 35.0, -30.0};
  static constexpr double kScale[] = {1.0, 0.85, 1.2, 1.0, 0.7};
  cv::Mat mirrored;
  cv::flip(grey, mirrored, 1);
  const cv::Point2f centre(static_cast<float>(grey.cols) / 2.0f, static_cast<float>(grey.rows) / 2.0f);
  const cv::Mat warp = cv::getRotationMatrix2D(centre, kAngleDeg[variant], kScale[variant]);
  cv::Mat view;
  cv::warpAffine(mirrored, view, warp, grey.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return view;
}

bool same_place(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d delta = a.inverse() * b;
  const double angle_deg = Eigen::AngleAxisd(delta.rotation()).angle() * 180.0 / M_PI;
  return delta.translation().norm() <= 0.3 && angle_deg <= 20.0;
}

// The interface both contenders are measured through.
class Contender {
 public:
  virtual ~Contender() = default;
  virtual void add(KeyframeId id, const std::vector<Descriptor>& descriptors) = 0;
  // Whatever an index must do between adds and the next query (LSH: build the tables).
  virtual void prepare() {}
  virtual std::vector<PlaceCandidate> query(const std::vector<Descriptor>& descriptors,
                                            std::size_t max_candidates,
                                            const std::vector<KeyframeId>& excluded) const = 0;
};

class VocabularyContender : public Contender {
 public:
  explicit VocabularyContender(const vkloco::slam::PlaceIndexOptions& options) : index_(options) {}
  void add(KeyframeId id, const std::vector<Descriptor>& descriptors) override {
    index_.add(id, descriptors);
  }
  std::vector<PlaceCandidate> query(const std::vector<Descriptor>& descriptors,
                                    std::size_t max_candidates,
                                    const std::vector<KeyframeId>& excluded) const override {
    return index_.query(descriptors, max_candidates, excluded);
  }

 private:
  vkloco::slam::PlaceIndex index_;
};

struct LshParameters {
  int tables = 12;
  int key_bits = 20;
  int probe_level = 2;
  int neighbours = 4;        // per query descriptor
  int max_distance = 50;     // Hamming; ORB-SLAM's TH_LOW
};

// FLANN LSH (Lv et al. multi-probe) over every stored descriptor; each query descriptor
// votes once for each keyframe among its nearest neighbours within max_distance; votes
// are divided by sqrt(keyframe features x query features). OpenCV's LSH cannot add to
// built tables, so every change means a full rebuild (prepare()).
class LshContender : public Contender {
 public:
  explicit LshContender(const LshParameters& parameters) : parameters_(parameters) {}

  void add(KeyframeId id, const std::vector<Descriptor>& descriptors) override {
    for (const Descriptor& d : descriptors) {
      rows_.push_back(d);
      owner_.push_back(static_cast<std::uint32_t>(ids_.size()));
    }
    ids_.push_back(id);
    feature_counts_.push_back(descriptors.size());
  }

  void prepare() override {
    features_ = cv::Mat(static_cast<int>(rows_.size()), 32, CV_8U, rows_.data()).clone();
    // LshTable draws its bit masks from cv::theRNG(): seeded, the tables are reproducible.
    const cv::RNG saved = cv::theRNG();
    cv::theRNG() = cv::RNG(0x5eed);
    index_ = std::make_unique<cv::flann::Index>(
        features_,
        cv::flann::LshIndexParams(parameters_.tables, parameters_.key_bits, parameters_.probe_level),
        cvflann::FLANN_DIST_HAMMING);
    cv::theRNG() = saved;
  }

  std::vector<PlaceCandidate> query(const std::vector<Descriptor>& descriptors,
                                    std::size_t max_candidates,
                                    const std::vector<KeyframeId>& excluded) const override {
    if (descriptors.empty() || !index_) return {};
    cv::Mat query(static_cast<int>(descriptors.size()), 32, CV_8U,
                  const_cast<Descriptor*>(descriptors.data()));
    cv::Mat indices, distances;
    index_->knnSearch(query, indices, distances, parameters_.neighbours, cv::flann::SearchParams());
    std::vector<double> votes(ids_.size(), 0.0);
    std::vector<std::uint32_t> voted;
    for (int r = 0; r < indices.rows; ++r) {
      voted.clear();
      for (int k = 0; k < indices.cols; ++k) {
        const int row = indices.at<int>(r, k);
        if (row < 0 || distances.at<int>(r, k) > parameters_.max_distance) continue;
        const std::uint32_t owner = owner_[static_cast<std::size_t>(row)];
        if (std::find(voted.begin(), voted.end(), owner) != voted.end()) continue;
        voted.push_back(owner);
        votes[owner] += 1.0;
      }
    }
    std::vector<PlaceCandidate> candidates;
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      if (votes[i] == 0.0 || std::find(excluded.begin(), excluded.end(), ids_[i]) != excluded.end()) {
        continue;
      }
      const double norm = std::sqrt(static_cast<double>(feature_counts_[i] * descriptors.size()));
      candidates.push_back({ids_[i], votes[i] / norm});
    }
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.score != b.score ? a.score > b.score : a.keyframe < b.keyframe;
    });
    if (candidates.size() > max_candidates) candidates.resize(max_candidates);
    return candidates;
  }

 private:
  LshParameters parameters_;
  std::vector<Descriptor> rows_;
  std::vector<std::uint32_t> owner_;  // row -> keyframe position
  std::vector<KeyframeId> ids_;
  std::vector<std::size_t> feature_counts_;
  cv::Mat features_;
  std::unique_ptr<cv::flann::Index> index_;
};

struct Data {
  std::vector<Eigen::Isometry3d> w_T_c;
  std::vector<std::vector<Descriptor>> frames;       // frame index -> descriptors
  std::vector<std::vector<Descriptor>> distractors;  // kLargeIndex - real keyframes of them
  double orb_ms = 0.0;                               // mean per frame
};

Data load(const std::filesystem::path& folder) {
  Data data;
  data.w_T_c = vkloco::io::read_redwood_log(folder / "open3d_trajectory.log");
  if (data.w_T_c.size() != kFrames) {
    throw vkloco::Error(folder.string() + ": expected 211 poses, got " + std::to_string(data.w_T_c.size()));
  }
  std::vector<cv::Mat> images;
  for (int i = 0; i < kFrames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "image/%05d.jpg", i);
    cv::Mat grey = cv::imread((folder / name).string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw vkloco::Error("cannot read " + (folder / name).string());
    images.push_back(grey);
  }
  const auto start = Clock::now();
  for (const cv::Mat& grey : images) data.frames.push_back(orb_descriptors(grey));
  data.orb_ms = ms_since(start) / kFrames;
  const std::size_t real = (kFrames + kKeyframeStride - 1) / kKeyframeStride;
  for (int variant = 0; data.distractors.size() < kLargeIndex - real; ++variant) {
    for (int i = 0; i < kFrames && data.distractors.size() < kLargeIndex - real; ++i) {
      data.distractors.push_back(orb_descriptors(distractor_view(images[i], variant)));
    }
  }
  return data;
}

struct Setting {
  std::string name;
  int keyframe_stride = kKeyframeStride;
  bool distractors = false;
  bool exclude_neighbours = false;
};

struct Result {
  std::string contender;
  std::string setting;
  std::size_t keyframes = 0;
  int queries = 0;  // with a right answer in the index
  double recall_at_1 = 0.0;
  double recall_at_5 = 0.0;
  double add_ms_mean = 0.0;
  double add_ms_max = 0.0;
  double prepare_ms = 0.0;
  double query_ms_mean = 0.0;
  double query_ms_p95 = 0.0;
};

Result measure(const std::string& name, const std::function<std::unique_ptr<Contender>()>& make,
               const Data& data, const Setting& setting) {
  Result result{.contender = name, .setting = setting.name};
  std::unique_ptr<Contender> index = make();
  std::vector<int> keyframe_frames;
  std::vector<double> add_ms;
  for (int f = 0; f < kFrames; f += setting.keyframe_stride) {
    const auto start = Clock::now();
    index->add(f, data.frames[f]);
    add_ms.push_back(ms_since(start));
    keyframe_frames.push_back(f);
  }
  if (setting.distractors) {
    for (std::size_t d = 0; d < data.distractors.size(); ++d) {
      const auto start = Clock::now();
      index->add(kFirstDistractor + static_cast<KeyframeId>(d), data.distractors[d]);
      add_ms.push_back(ms_since(start));
    }
  }
  result.keyframes = add_ms.size();
  result.add_ms_mean = mean(add_ms);
  result.add_ms_max = *std::max_element(add_ms.begin(), add_ms.end());
  const auto prepare_start = Clock::now();
  index->prepare();
  result.prepare_ms = ms_since(prepare_start);

  std::vector<double> query_ms;
  int hits_1 = 0, hits_5 = 0;
  for (int q = 0; q < kFrames; ++q) {
    if (q % setting.keyframe_stride == 0) continue;
    std::vector<KeyframeId> excluded;
    bool answerable = false;
    for (int f : keyframe_frames) {
      if (setting.exclude_neighbours && std::abs(f - q) <= kNeighbourWindow) {
        excluded.push_back(f);
      } else {
        answerable = answerable || same_place(data.w_T_c[f], data.w_T_c[q]);
      }
    }
    if (!answerable) continue;
    const auto start = Clock::now();
    const std::vector<PlaceCandidate> candidates = index->query(data.frames[q], 5, excluded);
    query_ms.push_back(ms_since(start));
    const auto right = [&](const PlaceCandidate& c) {
      return c.keyframe < kFirstDistractor && same_place(data.w_T_c[c.keyframe], data.w_T_c[q]);
    };
    hits_1 += !candidates.empty() && right(candidates.front());
    hits_5 += std::any_of(candidates.begin(), candidates.end(), right);
  }
  result.queries = static_cast<int>(query_ms.size());
  result.recall_at_1 = static_cast<double>(hits_1) / result.queries;
  result.recall_at_5 = static_cast<double>(hits_5) / result.queries;
  result.query_ms_mean = mean(query_ms);
  std::sort(query_ms.begin(), query_ms.end());
  result.query_ms_p95 = query_ms[query_ms.size() * 95 / 100];
  return result;
}

}  // namespace

int main(int argc, char** argv) try {
  const std::filesystem::path folder = argc > 1 ? argv[1] : VKLOCO_ICL_DIR;
  const std::string only = argc > 2 ? argv[2] : "";
  const Data data = load(folder);
  std::printf("ORB (1000 features, 640x480 grey): %.1f ms per frame\n", data.orb_ms);

  const std::vector<Setting> settings = {
      {.name = "every 5th frame a keyframe (43)"},
      {.name = "every 10th frame a keyframe (22)", .keyframe_stride = 10},
      {.name = "43 keyframes, neighbours +-15 excluded", .exclude_neighbours = true},
      {.name = "1000 keyframes (43 + 957 distractors)", .distractors = true},
      {.name = "1000 keyframes, neighbours +-15 excluded", .distractors = true, .exclude_neighbours = true},
  };
  std::vector<std::pair<std::string, std::function<std::unique_ptr<Contender>()>>> contenders;
  // The library's defaults, and DBoW2's plain rule (split every node down to L=4).
  for (const vkloco::slam::PlaceIndexOptions& o :
       {vkloco::slam::PlaceIndexOptions{}, vkloco::slam::PlaceIndexOptions{.depth = 4, .min_split_descriptors = 0}}) {
    char name[96];
    std::snprintf(name, sizeof name, "vocabulary tree k=%d L=%d split>=%zu", o.branching, o.depth,
                  o.min_split_descriptors);
    contenders.emplace_back(name, [o] { return std::make_unique<VocabularyContender>(o); });
  }
  // FLANN's default LSH, and the fastest of the settings tried (2026-12-16: 20 tables of
  // 16 bits was slower at 1000 keyframes and no better).
  for (const LshParameters& p : {LshParameters{}, LshParameters{.tables = 12, .key_bits = 20, .probe_level = 0}}) {
    char name[96];
    std::snprintf(name, sizeof name, "FLANN LSH %d tables %d bits probe %d, %d-NN voting", p.tables,
                  p.key_bits, p.probe_level, p.neighbours);
    contenders.emplace_back(name, [p] { return std::make_unique<LshContender>(p); });
  }

  std::printf("| contender | setting | keyframes | queries | recall@1 | recall@5 | add ms (mean / max) "
              "| build ms | query ms (mean / p95) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  nlohmann::json json = {{"benchmark", "place_recognition"}, {"orb_ms", data.orb_ms}, {"results", nlohmann::json::array()}};
  for (const auto& [name, make] : contenders) {
    if (name.find(only) == std::string::npos) continue;
    double first_query_ms = 0.0;
    for (const Setting& setting : settings) {
      if (first_query_ms > kSlowQueryMs) {
        std::printf("| %s | %s | skipped: slower than %.0f ms a query with 43 keyframes |\n", name.c_str(),
                    setting.name.c_str(), kSlowQueryMs);
        continue;
      }
      const Result r = measure(name, make, data, setting);
      if (&setting == &settings.front()) first_query_ms = r.query_ms_mean;
      std::printf("| %s | %s | %zu | %d | %.3f | %.3f | %.2f / %.1f | %.0f | %.2f / %.2f |\n",
                  r.contender.c_str(), r.setting.c_str(), r.keyframes, r.queries, r.recall_at_1,
                  r.recall_at_5, r.add_ms_mean, r.add_ms_max, r.prepare_ms, r.query_ms_mean,
                  r.query_ms_p95);
      std::fflush(stdout);
      json["results"].push_back({{"contender", r.contender}, {"setting", r.setting},
                                 {"keyframes", r.keyframes}, {"queries", r.queries},
                                 {"recall_at_1", r.recall_at_1}, {"recall_at_5", r.recall_at_5},
                                 {"add_ms_mean", r.add_ms_mean}, {"add_ms_max", r.add_ms_max},
                                 {"build_ms", r.prepare_ms}, {"query_ms_mean", r.query_ms_mean},
                                 {"query_ms_p95", r.query_ms_p95}});
    }
  }
  std::printf("%s\n", json.dump().c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "vkloco-bench-place: %s\n", e.what());
  return 1;
}
