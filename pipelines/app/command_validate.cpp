#include <iostream>

#include "commands.h"
#include "dingdent/pipeline/chain.h"

namespace dingdent::app {

void addValidateCommand(CLI::App& app, Action& action) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("validate", "check a chain YAML without running it");
  cmd->add_option("chain", *path, "chain YAML file")->required();
  cmd->callback([path, &action] {
    action = [path] {
      const pipeline::Chain chain = pipeline::loadChainFile(*path);
      std::cout << *path << ": valid chain of " << chain.stages.size() << " stage" << (chain.stages.size() == 1 ? "" : "s") << ":";
      for (const auto& s : chain.stages) std::cout << " " << s.name();
      std::cout << "\n";
      return 0;
    };
  });
}

}  // namespace dingdent::app
