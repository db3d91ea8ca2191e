# Splitting work across cluster jobs: the K/N shard of a list of runs and the manifest a shard
# folder carries so that `dingdent merge` can check that every shard is there exactly once.
dingdent_module(NAME cluster SOURCES
  src/shard.cpp
  src/shard_manifest.cpp
  DEPENDS dingdent::common nlohmann_json::nlohmann_json)
