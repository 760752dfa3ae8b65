// `nanoteleop keys`: every scenario key with its default and meaning (the source of docs/scenario.md's tables).
#include <iostream>
#include <string>

#include "apps/commands.h"
#include "common/quantity.h"
#include "config/scenario_schema.h"

namespace nanoteleop::apps {
namespace {

std::string KindText(const config::KeySpec& spec) {
  switch (spec.kind) {
    case config::ValueKind::kQuantity: {
      if (spec.dimension.IsDimensionless()) return "number";
      return common::DescribeDimension(spec.dimension);
    }
    case config::ValueKind::kBoolean: return "true/false";
    case config::ValueKind::kInteger: return "integer";
    case config::ValueKind::kText: return "name";
    case config::ValueKind::kChoice: {
      std::string text = "one of ";
      for (std::size_t i = 0; i < spec.choices.size(); ++i) text += (i ? ", " : "") + spec.choices[i];
      return text;
    }
  }
  return "";
}

}  // namespace

CLI::App* AddKeysCommand(CLI::App& app, KeysOptions& options) {
  CLI::App* command = app.add_subcommand("keys", "List every scenario key with its default and meaning.");
  command->add_flag("--markdown", options.markdown, "Print a Markdown table (as in docs/scenario.md).");
  SetExamples(command, {
                          "nanoteleop keys",
                          "nanoteleop keys --markdown"});
  return command;
}

int RunKeysCommand(const KeysOptions& options) {
  const auto& schema = config::ScenarioSchema();
  if (options.markdown) {
    std::cout << "| key | default | kind | meaning |\n|---|---|---|---|\n";
    for (const auto& spec : schema) {
      std::cout << "| `" << spec.key << "` | `" << spec.default_value << "` | " << KindText(spec) << " | "
                << spec.doc << " |\n";
    }
    return 0;
  }
  for (const auto& spec : schema) {
    std::cout << spec.key << " = " << spec.default_value << "    [" << KindText(spec) << "]\n    " << spec.doc
              << "\n";
  }
  return 0;
}

}  // namespace nanoteleop::apps
