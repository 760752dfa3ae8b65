#pragma once
/// The live session's frames travel through common::LatestValue (common/latest_value.h), the seqlock cell that the
/// DDS endpoints' real-time mailboxes use too.
#include "common/latest_value.h"

namespace nanoteleop::live {
using common::LatestValue;
}  // namespace nanoteleop::live
