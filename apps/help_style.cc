#include <string>

#include "apps/commands.h"

namespace nanoteleop::apps {

void SetExamples(CLI::App* command, std::initializer_list<const char*> examples) {
  std::string footer = "\nExamples:\n";
  for (const char* example : examples) footer += std::string("  ") + example + "\n";
  command->footer(footer);
}

}  // namespace nanoteleop::apps
