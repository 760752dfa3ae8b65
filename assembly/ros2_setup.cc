#include "assembly/ros2_setup.h"

#include "assembly/scenario_errors.h"

namespace nanoteleop::assembly {
namespace {

constexpr FieldKey kFieldKeys[] = {
    {"Ros2TopicNames.tip_wrench", "ros2.tip_wrench_topic"},
    {"Ros2TopicNames.handle_wrench", "ros2.handle_wrench_topic"},
    {"Ros2TopicNames.tip_position", "ros2.tip_position_topic"},
    {"Ros2TopicNames.tip_gap", "ros2.tip_gap_topic"},
    {"Ros2TopicNames.device_pose", "ros2.device_pose_topic"},
};

teleop::Ros2TopicNames BuildRos2TopicNamesOrThrow(const config::Scenario& scenario) {
  teleop::Ros2TopicNames topics;
  topics.tip_wrench = scenario.GetText("ros2.tip_wrench_topic");
  topics.handle_wrench = scenario.GetText("ros2.handle_wrench_topic");
  topics.tip_position = scenario.GetText("ros2.tip_position_topic");
  topics.tip_gap = scenario.GetText("ros2.tip_gap_topic");
  topics.device_pose = scenario.GetText("ros2.device_pose_topic");
  topics.ValidateOrThrow();
  return topics;
}

}  // namespace

Ros2Setup BuildRos2Setup(const config::Scenario& scenario) {
  Ros2Setup setup;
  setup.enabled = scenario.GetBoolean("ros2.enabled");
  if (setup.enabled) setup.topics = BuildRos2TopicNames(scenario);
  return setup;
}

teleop::Ros2TopicNames BuildRos2TopicNames(const config::Scenario& scenario) {
  return AsScenarioError(scenario, [&] { return BuildRos2TopicNamesOrThrow(scenario); }, kFieldKeys);
}

}  // namespace nanoteleop::assembly
