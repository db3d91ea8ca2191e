#include <iostream>

#include "commands.h"
#include "dingdent/pipeline/stage_registry.h"

namespace dingdent::app {

void addStagesCommand(CLI::App& app, Action& action) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("stages", "list every stage type with its parameters");
  cmd->add_flag("--markdown", *markdown, "print docs/stages.md");
  cmd->callback([markdown, &action] {
    action = [markdown] {
      const auto& registry = pipeline::StageRegistry::builtin();
      if (*markdown) {
        std::cout << pipeline::stageReferenceMarkdown(registry);
        return 0;
      }
      for (const auto& [type, info] : registry.all()) {
        std::cout << type << "\n  " << info.summary << "\n  needs: " << pipeline::describeDataSet(info.needs)
                  << "; produces: " << pipeline::describeDataSet(info.produces) << "\n";
        for (const auto& p : info.params)
          std::cout << "    " << p.name << " (" << pipeline::paramTypeName(p.type) << (p.allow_auto ? " or auto" : "")
                    << ", default " << pipeline::formatParamValue(p.default_value) << "): " << p.help << "\n";
      }
      return 0;
    };
  });
}

}  // namespace dingdent::app
