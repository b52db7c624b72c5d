// Fuzz target model_store: ModelStore::load (vantage/perception/recognize.h) on a small store
// written once by ModelStore::write (4 signatures, 2 classes), with one file replaced by the
// input, then one classification. Input: byte 0 % 4 picks the file: 0 manifest.json (as is),
// 1 signatures.npy, 2 labels.npy, 3 views.npy; for an array the manifest's SHA-256 of it is
// set to the new content's, so the array's own checks are what is fuzzed. The rest is the
// file's content. (index.flann is not fuzzed: load never parses it, it compares its hash with
// the index it rebuilds.) VANTAGE_FUZZ_WRITE_SEEDS=DIR writes corpus/model_store's seeds.
#include <cstdlib>
#include <iterator>
#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "vantage/core/hash.h"
#include "vantage/perception/recognize.h"

namespace {

namespace fs = std::filesystem;

const char* const kFiles[] = {"manifest.json", "signatures.npy", "labels.npy", "views.npy"};

struct Work {
  fs::path base, dir;
  nlohmann::json manifest;
  std::vector<std::string> files;  ///< kFiles' seed contents, written anew before each input
};

Work& work() {
  static Work w = [] {
    using namespace vantage;
    Work w;
    w.base = fuzz::subDir("model_store", "base");
    w.dir = fuzz::subDir("model_store", "store");
    ModelStoreInfo info;
    info.classes = {"can", "box"};
    info.objects = {{"can", "can", "can.obj", "", 2}, {"box", "box", "box.obj", "", 2}};
    info.k = 3;
    info.k_source = "fuzz seed";
    info.unknown_distance = 0.5;
    info.unknown_rule = "fuzz seed";
    ModelStoreData data;
    const int n = 4;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < kVfhBins; ++j)
        data.signatures.push_back(static_cast<float>((i * 7 + j) % 13) / 13.0f);
      data.labels.push_back(i / 2);  // views' object i / 2 is of class i / 2
      for (float v : {static_cast<float>(i / 2), 45.0f * i, 1.5f, 1.0f, 500.0f})
        data.views.push_back(v);
    }
    try {
      ModelStore::write(w.base, info, data);
      for (const auto& e : fs::directory_iterator(w.base))
        fuzz::copyFile(e.path(), w.dir / e.path().filename());
      for (const char* f : kFiles) w.files.push_back(fuzz::readFile(w.base / f));
      (void)ModelStore::load(w.dir);
    } catch (const std::exception& e) {
      fuzz::fail(std::string("the seed model store does not write and load: ") + e.what());
    }
    std::ifstream in(w.base / "manifest.json");
    w.manifest = nlohmann::json::parse(in);
    // VANTAGE_FUZZ_WRITE_SEEDS=DIR: writes the seed corpus (each file after its selector byte).
    if (const char* seeds = std::getenv("VANTAGE_FUZZ_WRITE_SEEDS")) {
      for (size_t i = 0; i < std::size(kFiles); ++i) {
        std::ifstream f(w.base / kFiles[i], std::ios::binary);
        const std::string body((std::istreambuf_iterator<char>(f)),
                               std::istreambuf_iterator<char>());
        fuzz::writeFile(fs::path(seeds) / (std::to_string(i) + "_" + kFiles[i]),
                        std::string(1, static_cast<char>(i)) + body);
      }
    }
    return w;
  }();
  return w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  if (size < 1) return 0;
  Work& w = work();
  for (size_t i = 0; i < std::size(kFiles); ++i) fuzz::writeFile(w.dir / kFiles[i], w.files[i]);
  const size_t pick = data[0] % std::size(kFiles);
  fuzz::writeFile(w.dir / kFiles[pick], data + 1, size - 1);
  if (pick > 0) {
    nlohmann::json m = w.manifest;
    m["files_sha256"][kFiles[pick]] =
        sha256Hex(std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
    fuzz::writeFile(w.dir / "manifest.json", m.dump(2));
  }
  fuzz::contract("ModelStore::load + classify", [&] {
    const ModelStore s = ModelStore::load(w.dir);
    if (s.size() < 1) fuzz::fail("ModelStore::load: a store without signatures");
    (void)s.classify(s.signature(0), s.info().k);
    (void)s.nearestExact(s.signature(s.size() - 1), s.info().k);
  });
  return 0;
}
