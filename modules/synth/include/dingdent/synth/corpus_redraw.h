#pragma once
// A validation draw (`dingdent synth CORPUS --redraw SEED`): the corpus's distributions drawn
// again from another seed, every scene labelled train. A choice made on the train split can
// then be checked on scenes of train's distributions that nothing was tuned on, without
// looking at the test split or the sealed one: docs/results-notes.md uses two such draws
// (seeds 51000 and 61000, 200 scenes each).
//
// Scene k of a corpus is drawn from seed + k alone (corpus_sampler.h), so a redraw whose
// seeds seed + 1 .. seed + scenes meet the corpus's own would remake some of its scenes,
// test and sealed ones among them, labelled train: such a seed is refused.
#include <cstdint>
#include <string>
#include <vector>

#include "dingdent/synth/scene_spec_loader.h"

namespace dingdent::synth {

struct CorpusRedraw {
  std::uint64_t seed = 0;
  int scenes = 0;  // 0: as many as the corpus has
};

// The scenes of the corpus spec in `yaml_text` (a `distributions` file) drawn anew.
// Throws dingdent::InputError("<where>[: distributions...]", ...) for a spec without
// distributions or a seed whose scenes would meet the corpus's own.
std::vector<SceneEntry> parseRedrawnCorpus(const std::string& yaml_text, const std::string& where, const CorpusRedraw& redraw);
std::vector<SceneEntry> loadRedrawnCorpus(const std::string& path, const CorpusRedraw& redraw);

}  // namespace dingdent::synth
