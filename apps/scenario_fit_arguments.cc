// The scenario fit's command-line values parsed into calibration's options (scenario_fit_arguments.h).
#include "apps/scenario_fit_arguments.h"

#include <string>
#include <vector>

#include "calibration/log_table.h"
#include "common/quantity.h"
#include "common/text.h"

namespace nanoteleop::apps {
namespace {

[[noreturn]] void Refuse(std::string_view option, std::string_view text, std::string_view rule) {
  throw config::ScenarioError(std::string(option) + " " + std::string(text) + ": " + std::string(rule));
}

std::string Trim(std::string_view s) { return std::string(common::Trim(s, common::kWhitespaceAndQuotes)); }

std::vector<std::string> SplitColon(std::string_view text) {
  std::vector<std::string> parts;
  for (const std::string_view part : common::SplitFields(text, ':')) parts.push_back(Trim(part));
  return parts;
}

const char* KindName(config::ValueKind kind) {
  switch (kind) {
    case config::ValueKind::kBoolean:
      return "a boolean key";
    case config::ValueKind::kChoice:
      return "a choice key";
    case config::ValueKind::kInteger:
      return "an integer key";
    case config::ValueKind::kText:
      return "a text key";
    case config::ValueKind::kQuantity:
      break;
  }
  return "a quantity key";
}

// SI per data unit for a column of `expected` dimension; `option`/`text` name the option in errors.
double UnitFactor(const std::string& unit, const common::Dimension& expected, std::string_view option,
                  std::string_view text) {
  if (unit.empty()) return 1.0;
  common::Quantity q;
  try {
    q = common::ParseQuantity("1 " + unit);
  } catch (const common::QuantityError& error) {
    Refuse(option, text, "unit \"" + unit + "\": " + error.what());
  }
  if (q.dimension != expected) {
    Refuse(option, text, "unit \"" + unit + "\" " + common::DimensionMismatch(q, expected));
  }
  return q.value;
}

}  // namespace

calibration::FreeKey ParseFreeKey(const config::Scenario& scenario, std::string_view text) {
  const std::string_view option = "--free";
  const auto equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0 || equals + 1 == text.size()) {
    Refuse(option, text, "must read key=initial[:lower:upper], e.g. tip.radius=\"25 nm:5 nm:50 nm\"");
  }
  calibration::FreeKey free;
  free.key = Trim(text.substr(0, equals));
  const config::KeySpec* spec = nullptr;
  for (const auto& s : scenario.schema()) {
    if (s.key == free.key) spec = &s;
  }
  if (!spec) {
    const std::string suggestion = config::SuggestKey(scenario.schema(), free.key);
    Refuse(option, text, "unknown scenario key '" + free.key + "'" +
                             (suggestion.empty() ? std::string("; see nanoteleop keys") : " (did you mean " + suggestion + "?)"));
  }
  if (spec->kind != config::ValueKind::kQuantity) {
    Refuse(option, text, free.key + " is " + KindName(spec->kind) + "; only quantity keys (numbers with a unit) can be fitted");
  }
  free.unit = common::SiUnitSymbol(spec->dimension);
  const std::vector<std::string> parts = SplitColon(text.substr(equals + 1));
  if (parts.size() != 1 && parts.size() != 3) {
    Refuse(option, text, "must read key=initial[:lower:upper] (one value or three)");
  }
  const char* const names[] = {"initial value", "lower bound", "upper bound"};
  std::vector<double> values;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    common::Quantity q;
    try {
      q = common::ParseQuantity(parts[i]);
    } catch (const common::QuantityError& error) {
      Refuse(option, text, std::string(names[i]) + ": " + error.what());
    }
    if (const std::string why = common::DimensionMismatch(q, spec->dimension); !why.empty()) {
      Refuse(option, text, std::string(names[i]) + " \"" + parts[i] + "\" " + why);
    }
    // The key's own rule (e.g. > 0), as the scenario loader states it.
    try {
      config::Scenario probe = scenario;
      probe.ApplySet(free.key + "=" + parts[i]);
    } catch (const config::ScenarioError& error) {
      Refuse(option, text, std::string(names[i]) + ": " + error.what());
    }
    values.push_back(q.value);
  }
  free.initial = values[0];
  if (values.size() == 3) {
    free.lower = values[1];
    free.upper = values[2];
    if (!(values[1] < values[2])) {
      Refuse(option, text, "lower bound (" + parts[1] + ") must be < upper bound (" + parts[2] + ")");
    }
    if (values[0] < values[1] || values[0] > values[2]) {
      Refuse(option, text, "initial value (" + parts[0] + ") must lie within [" + parts[1] + ", " + parts[2] + "]");
    }
  }
  return free;
}

calibration::MatchSpec ParseMatch(std::string_view text) {
  const std::string_view option = "--match";
  const auto equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0 || equals + 1 == text.size()) {
    Refuse(option, text, "must read SIMULATED=COLUMN[:UNIT[:SIGMA]], e.g. tip_force_N=F:nN:0.05");
  }
  calibration::MatchSpec match;
  match.simulated_column = Trim(text.substr(0, equals));
  const std::vector<std::string> parts = SplitColon(text.substr(equals + 1));
  if (parts.size() > 3 || parts[0].empty()) Refuse(option, text, "must read SIMULATED=COLUMN[:UNIT[:SIGMA]]");
  match.data_column = parts[0];
  const common::Dimension dimension = calibration::ColumnDimension(match.simulated_column);
  if (parts.size() >= 2) {
    match.unit = parts[1];
    match.data_factor = UnitFactor(match.unit, dimension, option, text);
  }
  if (parts.size() == 3) {
    common::Quantity q;
    try {
      q = common::ParseQuantity(parts[2]);
    } catch (const common::QuantityError& error) {
      Refuse(option, text, std::string("sigma: ") + error.what());
    }
    double sigma = q.value;
    if (q.has_unit) {
      if (q.dimension != dimension) Refuse(option, text, "sigma \"" + parts[2] + "\" " + common::DimensionMismatch(q, dimension));
    } else {
      sigma *= match.data_factor;
    }
    if (!(sigma > 0.0)) Refuse(option, text, "sigma (" + parts[2] + ") must be > 0");
    match.sigma = sigma;
  }
  return match;
}

calibration::AbscissaSpec ParseMatchBy(std::string_view text) {
  const std::string_view option = "--match-by";
  calibration::AbscissaSpec spec;
  const auto equals = text.find('=');
  if (equals == 0 || text.empty()) Refuse(option, text, "must read SIMULATED[=COLUMN[:UNIT]], e.g. piezo_position_m=Z:nm");
  spec.simulated_column = Trim(text.substr(0, equals));
  spec.data_column = spec.simulated_column;
  if (equals != std::string_view::npos) {
    const std::vector<std::string> parts = SplitColon(text.substr(equals + 1));
    if (parts.size() > 2 || parts[0].empty()) Refuse(option, text, "must read SIMULATED[=COLUMN[:UNIT]]");
    spec.data_column = parts[0];
    if (parts.size() == 2) {
      spec.data_factor = UnitFactor(parts[1], calibration::ColumnDimension(spec.simulated_column), option, text);
    }
  }
  return spec;
}

}  // namespace nanoteleop::apps
