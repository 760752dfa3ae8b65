// `nanoteleop materials`: the material table the scenario keys tip.material and sample.material refer to.
#include <cstdio>
#include <iostream>
#include <string>

#include "apps/commands.h"
#include "common/physical_constants.h"
#include "common/validation.h"
#include "nanophysics/materials.h"

namespace nanoteleop::apps {

CLI::App* AddMaterialsCommand(CLI::App& app, MaterialsOptions& options) {
  CLI::App* command = app.add_subcommand(
      "materials", "List the material table: Hamaker constant, Young's modulus, Poisson ratio, density, "
                   "dispersive surface energy and water contact angle of each material.");
  command->add_flag("--markdown", options.markdown, "Print a Markdown table (as in docs/materials.md).");
  SetExamples(command, {
                          "nanoteleop materials",
                          "nanoteleop materials --markdown"});
  return command;
}

int RunMaterialsCommand(const MaterialsOptions& options) {
  const char* format = options.markdown ? "| `%s` | %s | %s | %s | %s | %s | %s | %s |\n"
                                        : "%-16s A=%-12s E=%-10s nu=%-5s rho=%-12s gamma=%-14s theta=%-7s %s\n";
  if (options.markdown) {
    std::cout << "| name | Hamaker A (self, vacuum) | E | ν | ρ | γ (dispersive) | water θ | note |\n"
                 "|---|---|---|---|---|---|---|---|\n";
  }
  for (const auto& m : nanophysics::Materials()) {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.0f deg", m.water_contact_angle * 180.0 / common::kPi);
    char line[1024];
    std::snprintf(line, sizeof line, format, std::string(m.name).c_str(),
                  common::FormatQuantity(m.hamaker_constant, "J").c_str(),
                  common::FormatQuantity(m.youngs_modulus, "Pa").c_str(),
                  common::FormatQuantity(m.poisson_ratio, "").c_str(),
                  common::FormatQuantity(m.density, "kg/m^3").c_str(),
                  common::FormatQuantity(m.surface_energy, "J/m^2").c_str(), angle, std::string(m.note).c_str());
    std::cout << line;
  }
  return 0;
}

}  // namespace nanoteleop::apps
