# Shards, their manifests and `dingdent merge` (experiment and batch), and batch --watch.
dingdent_test(NAME cluster
  SOURCES test_shard.cpp test_experiment_shards.cpp test_batch_shards.cpp test_batch_watch.cpp
  LIBS dingdent::cluster dingdent::experiment nlohmann_json::nlohmann_json)
add_dependencies(test_cluster dingdent_app)
