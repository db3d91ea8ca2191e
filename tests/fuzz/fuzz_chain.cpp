// libFuzzer target for the YAML chain loader: the input bytes are a chain file's text,
// loaded with dingdent::pipeline::loadChainText against the built-in registry, and, when
// it loads, given the overrides written in it as comment lines "#set stage.key=value" and
// checked with validateChain for a raw cloud input, as `dingdent run --config FILE --set ...`
// does. A dingdent::InputError is the expected
// outcome for a bad chain; anything else is a finding.
#include <cstdint>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/data_kind.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    dingdent::pipeline::Chain chain = dingdent::pipeline::loadChainText(text, "fuzz.yaml");
    std::size_t at = 0;
    while ((at = text.find("#set ", at)) != std::string::npos) {
      at += 5;
      const std::string assignment = text.substr(at, text.find('\n', at) - at);
      try {
        dingdent::pipeline::applyOverride(chain, assignment);
      } catch (const dingdent::InputError&) {
      }
    }
    try {
      dingdent::pipeline::validateChain(chain, dingdent::pipeline::bits(dingdent::pipeline::DataKind::Points));
    } catch (const dingdent::InputError&) {
    }
  } catch (const dingdent::InputError&) {
  }
  return 0;
}
