#pragma once
// One design feature from its YAML map, as a scan spec writes it (scene_spec_loader.cpp's
// reader, for the corpus sampler, which places defects against the features it drew).
#include <yaml-cpp/yaml.h>

#include <string>

#include "dingdent/synth/design_feature.h"

namespace dingdent::synth {

// Throws dingdent::InputError("<where>...", ...) for a malformed feature.
DesignFeature featureFromYaml(const YAML::Node& node, const std::string& where);

}  // namespace dingdent::synth
