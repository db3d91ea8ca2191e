#pragma once
// A chain of an experiment as a YAML file of its own: the base chain's text with stages
// removed or their types replaced (and writers dropped unless kept). Overrides (`set`) are
// not baked in: they go to `dingdent run --set`, which checks them against the registry.
#include <string>

#include "dingdent/experiment/experiment_spec.h"

namespace dingdent::experiment {

// base_yaml: the chain file's text (or the built-in default chain's); source names it in
// errors. A replaced stage keeps its tag and inputs but not its options (they belong to the
// old type). Throws InputError when a replace or remove names no stage of the chain.
std::string makeChainVariant(const std::string& base_yaml, const std::string& source, const ChainSpec& chain);

}  // namespace dingdent::experiment
