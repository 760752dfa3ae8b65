// The dds.* keys and the scenario text master and slave compare (assembly/distributed_setup.h).
#include "assembly/distributed_setup.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "config/scenario_schema.h"

namespace nanoteleop::assembly {
namespace {

config::Scenario Scenario(std::initializer_list<const char*> sets) {
  config::Scenario scenario(config::ScenarioSchema());
  for (const char* set : sets) scenario.ApplySet(set);
  return scenario;
}

std::string RefusalOf(const config::Scenario& scenario) {
  try {
    BuildDistributedSetup(scenario);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "";
}

TEST(DistributedSetupTest, ReadsTheKeysAndRefusesOutOfRangeValuesNamingKeyValueAndRule) {
  const DistributedSetup setup =
      BuildDistributedSetup(Scenario({"dds.domain_id=17", "dds.partition=lab-a/rig_2", "dds.lockstep_timeout=2 s"}));
  EXPECT_EQ(setup.domain_id, 17u);
  EXPECT_EQ(setup.partition, "lab-a/rig_2");
  EXPECT_EQ(setup.lockstep_timeout_s, 2.0);
  EXPECT_EQ(setup.discovery_timeout_s, 10.0);
  EXPECT_EQ(RefusalOf(Scenario({"dds.domain_id=233"})),
            "--set: dds.domain_id: 233: must be <= 232 (the DDS and ROS 2 domain range)");
  EXPECT_NE(RefusalOf(Scenario({"dds.partition=lab*"})).find("dds.partition: lab*: may hold only letters"),
            std::string::npos);
  EXPECT_EQ(RefusalOf(Scenario({"dds.lockstep_timeout=2 h"})),
            "--set: dds.lockstep_timeout: 2 h: must be <= 1 h (a wait longer than that is a hung process)");

}

TEST(DistributedSetupTest, QuantitiesCompareByValueAndEveryOtherKeyAsWritten) {
  const std::string a = ScenarioExchangeText(Scenario({"tip.radius=20 nm", "logging.every=5"}));
  const std::string same = ScenarioExchangeText(Scenario({"tip.radius=0.02 um", "logging.every=1"}));
  EXPECT_TRUE(DifferingScenarioKeys(a, same).empty());  // one length, and logging is the master's alone
  const std::string other =
      ScenarioExchangeText(Scenario({"tip.radius=25 nm", "controller.architecture=four_channel"}));
  const std::vector<std::string> differing = DifferingScenarioKeys(a, other);
  ASSERT_EQ(differing.size(), 2u);
  EXPECT_EQ(differing[0], "controller.architecture: 'force_reflecting' here, 'four_channel' at the peer");
  EXPECT_EQ(differing[1], "tip.radius: '20 nm' here, '25 nm' at the peer");  // sorted by key
  // A key the peer's build does not know is listed as absent on that side.
  const std::vector<std::string> extra = DifferingScenarioKeys(a + "future.key: 1\t1\n", a);
  ASSERT_EQ(extra.size(), 1u);
  EXPECT_EQ(extra[0], "future.key: '1' here, (absent) at the peer");
}

// The master alone reads logging.* and device.*: a slave with other values there still joins.
TEST(DistributedSetupTest, KeysOnlyTheMasterReadsAreNotCompared) {
  const std::string master = ScenarioExchangeText(
      Scenario({"logging.every=10", "device.evdev.path=/dev/input/event7", "device.ros2.timeout=0.5 s"}));
  const std::string slave = ScenarioExchangeText(Scenario({}));
  EXPECT_TRUE(DifferingScenarioKeys(master, slave).empty());
  EXPECT_EQ(master.find("device."), std::string::npos);
  EXPECT_EQ(DifferingScenarioKeys(ScenarioExchangeText(Scenario({"tip.radius=25 nm"})), slave).size(), 1u);
}

// A file-valued key compares by the file's content: the same bytes under two paths (two hosts' checkouts) agree,
// one changed byte differs and the refusal names the key with both paths as written.
TEST(DistributedSetupTest, FileValuedKeysCompareByContentNotPath) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("nanoteleop-exchange-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string input = "time_s,x_m,y_m,z_m\n0,0,0,0.03\n1,0,0,0.0299\n";
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string here = write("here.csv", input);
  const std::string there = write("there.csv", input);
  std::string changed_text = input;
  changed_text[changed_text.size() - 2] = '8';
  const std::string changed = write("changed.csv", changed_text);
  const auto exchange = [](const std::string& path) {
    return ScenarioExchangeText(Scenario({("operator.input=" + path).c_str()}));
  };
  EXPECT_TRUE(DifferingScenarioKeys(exchange(here), exchange(there)).empty());
  const std::vector<std::string> differing = DifferingScenarioKeys(exchange(here), exchange(changed));
  ASSERT_EQ(differing.size(), 1u);
  EXPECT_EQ(differing[0], "operator.input: '" + here + "' here, '" + changed + "' at the peer");
  // A file that cannot be read compares as written (its builder refuses it with its own message).
  EXPECT_EQ(DifferingScenarioKeys(exchange((dir / "absent.csv").string()), exchange((dir / "absent.csv").string())),
            std::vector<std::string>{});
  EXPECT_EQ(DifferingScenarioKeys(exchange((dir / "absent.csv").string()), exchange(here)).size(), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace nanoteleop::assembly
