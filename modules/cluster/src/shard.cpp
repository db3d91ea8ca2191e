#include "dingdent/cluster/shard.h"

#include <cctype>

#include "dingdent/common/error.h"

namespace dingdent::cluster {
namespace {
constexpr std::size_t kMaxShards = 100000;

// Digits only (no sign, no spaces, no hex): "K/N" comes from a job script, and a typo there
// must stop the job rather than run some other shard.
bool parseCount(const std::string& text, std::size_t& out) {
  if (text.empty() || text.size() > 6) return false;
  out = 0;
  for (char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    out = out * 10 + static_cast<std::size_t>(c - '0');
  }
  return true;
}
}  // namespace

std::string Shard::text() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parseShard(const std::string& text, const std::string& option) {
  const auto slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !parseCount(text.substr(0, slash), shard.index) ||
      !parseCount(text.substr(slash + 1), shard.count))
    throw InputError(option, "'" + text + "' is not K/N (two whole numbers, e.g. 0/4)");
  if (shard.count < 1 || shard.count > kMaxShards)
    throw InputError(option, "N in '" + text + "' must be in [1, " + std::to_string(kMaxShards) + "]");
  if (shard.index >= shard.count)
    throw InputError(option, "K in '" + text + "' must be below N: K is 0-based (0.." + std::to_string(shard.count - 1) +
                                 "), as SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX");
  return shard;
}

}  // namespace dingdent::cluster
