#include "dingdent/cluster/shard_manifest.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dingdent/common/error.h"

namespace dingdent::cluster {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string describe(const ShardManifest& m) { return m.dir.string() + " (" + m.shard.text() + ")"; }

// The fields every shard of one run shares; the first manifest is the reference.
void requireSameRun(const ShardManifest& first, const ShardManifest& m) {
  const auto differs = [&](const std::string& what) {
    throw InputError(m.dir.string(), "is not a shard of the same run as " + first.dir.string() + " (" + what + " differs)");
  };
  if (m.kind != first.kind) differs("kind: " + m.kind + " against " + first.kind);
  if (m.source != first.source) differs("source: " + m.source + " against " + first.source);
  if (m.fingerprint != first.fingerprint) differs("the experiment or the options");
  if (m.shard.count != first.shard.count)
    differs("N: " + std::to_string(m.shard.count) + " against " + std::to_string(first.shard.count));
  if (m.total != first.total) differs("the number of items");
}
}  // namespace

void writeShardManifest(const fs::path& dir, const ShardManifest& m) {
  json items = json::array();
  for (const ShardItem& i : m.items) items.push_back({{"index", i.index}, {"id", i.id}, {"status", i.status}, {"error", i.error}, {"ran", i.ran}});
  const json j{{"kind", m.kind},          {"source", m.source},          {"fingerprint", m.fingerprint},
               {"shard", m.shard.index},  {"shards", m.shard.count},     {"total", m.total},
               {"items", items}};
  const fs::path path = dir / kShardManifestName;
  const fs::path tmp = dir / (std::string(".") + kShardManifestName + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << j.dump(2) << "\n";
    if (!out) throw InputError(path.string(), "cannot write");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string(), "cannot write: " + ec.message());
}

ShardManifest readShardManifest(const fs::path& dir) {
  const fs::path path = dir / kShardManifestName;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "missing: not a shard folder, or its shard has not finished");
  ShardManifest m;
  m.dir = dir;
  try {
    const json j = json::parse(in);
    m.kind = j.at("kind").get<std::string>();
    m.source = j.at("source").get<std::string>();
    m.fingerprint = j.at("fingerprint").get<std::string>();
    m.shard.index = j.at("shard").get<std::size_t>();
    m.shard.count = j.at("shards").get<std::size_t>();
    m.total = j.at("total").get<std::size_t>();
    for (const json& i : j.at("items"))
      m.items.push_back({i.at("index").get<std::size_t>(), i.at("id").get<std::string>(), i.at("status").get<std::string>(),
                         i.at("error").get<std::string>(), i.at("ran").get<bool>()});
  } catch (const json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + e.what());
  }
  if (m.shard.count < 1 || m.shard.index >= m.shard.count)
    throw InputError(path.string(), "shard " + m.shard.text() + " is not K/N with 0 <= K < N");
  for (const ShardItem& i : m.items)
    if (i.index >= m.total)
      throw InputError(path.string(), "item " + std::to_string(i.index) + " (" + i.id + ") is beyond the total of " +
                                          std::to_string(m.total));
  return m;
}

std::vector<ShardManifest> checkShardSet(std::vector<ShardManifest> manifests) {
  if (manifests.empty()) throw InputError("merge", "no shard folders given");
  const ShardManifest& first = manifests.front();
  std::map<std::size_t, const ShardManifest*> by_index;
  for (const ShardManifest& m : manifests) {
    requireSameRun(first, m);
    const auto [it, fresh] = by_index.emplace(m.shard.index, &m);
    if (!fresh) throw InputError(m.dir.string(), "shard " + m.shard.text() + " is given twice (also " + it->second->dir.string() + ")");
  }
  const std::size_t n = first.shard.count;
  for (std::size_t k = 0; k < n; ++k) {
    if (by_index.count(k)) continue;
    std::string given;
    for (const auto& [index, m] : by_index) given += (given.empty() ? "" : ", ") + describe(*m);
    throw InputError("shard " + Shard{k, n}.text(), "missing (given: " + given + ")");
  }
  std::sort(manifests.begin(), manifests.end(),
            [](const ShardManifest& a, const ShardManifest& b) { return a.shard.index < b.shard.index; });
  return manifests;
}

std::vector<ShardItem> mergedItems(const std::vector<ShardManifest>& shards) {
  const std::size_t total = shards.empty() ? 0 : shards.front().total;
  std::vector<const ShardManifest*> holder(total, nullptr);
  std::vector<ShardItem> out(total);
  for (const ShardManifest& m : shards) {
    for (const ShardItem& i : m.items) {
      if (holder[i.index])
        throw InputError(m.dir.string(), "item " + i.id + " is also in " + holder[i.index]->dir.string());
      holder[i.index] = &m;
      out[i.index] = i;
    }
  }
  for (std::size_t i = 0; i < total; ++i)
    if (!holder[i]) throw InputError("merge", "item " + std::to_string(i) + " of " + std::to_string(total) + " is in no shard");
  return out;
}

}  // namespace dingdent::cluster
