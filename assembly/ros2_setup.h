#pragma once
/// Scenario → the ROS 2 side of the DDS transport (docs/distributed.md "ROS 2"; keys `ros2.*`, docs/scenario.md).
/// Transport configuration, not a model parameter: the result is plain (teleop/ros2_names.h), so a DDS process
/// hands it to teleop_dds/ros2_topics.h (Ros2TopicParams::topics) without assembly/ depending on teleop_dds/. The
/// DDS domain is the session's own and is not read here.

#include "config/scenario.h"
#include "teleop/ros2_names.h"

namespace nanoteleop::assembly {

struct Ros2Setup {
  bool enabled = false;           ///< ros2.enabled
  teleop::Ros2TopicNames topics;  ///< ros2.*_topic; the struct's defaults when not enabled
};

/// Reads `ros2.enabled` and, only when it is true, the five topic names (so a name given with ros2.enabled false is
/// listed as not used). Throws config::ScenarioError on the key of a name that breaks a ROS 2 name rule or repeats
/// an earlier one (teleop/ros2_names.h), e.g. `touch.yaml:4: ros2.tip_gap_topic: /gap/: Ros2TopicNames.tip_gap
/// ("/gap/") must not end with '/'`.
Ros2Setup BuildRos2Setup(const config::Scenario& scenario);

/// The five topic names whatever `ros2.enabled` says: the `ros2` device of a live session (assembly/device_setup.h)
/// runs the ROS 2 side on them. Refuses a bad or repeated name as BuildRos2Setup does.
teleop::Ros2TopicNames BuildRos2TopicNames(const config::Scenario& scenario);

}  // namespace nanoteleop::assembly
