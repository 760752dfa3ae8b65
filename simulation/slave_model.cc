#include "simulation/slave_model.h"

#include "common/enum_names.h"
#include "common/validation.h"
#include "simulation/dynamic_slave.h"
#include "simulation/quasi_static_slave.h"

namespace nanoteleop::simulation {

namespace {

constexpr common::NameTable<SlaveModelKind, 2> kSlaveModelKindNames = {{
    {SlaveModelKind::kQuasiStatic, "quasi_static"},
    {SlaveModelKind::kDynamic, "dynamic"},
}};

}  // namespace

std::string_view SlaveModelKindName(SlaveModelKind kind) noexcept { return common::NameOf(kSlaveModelKindNames, kind); }

SlaveModelKind ParseSlaveModelKind(std::string_view name) {
  return common::ParseName(kSlaveModelKindNames, "slave.model", name);
}

std::string_view SlaveEventTypeName(SlaveEventType type) noexcept {
  switch (type) {
    case SlaveEventType::kJumpToContact:
      return "jump_to_contact";
    case SlaveEventType::kJumpOffContact:
      return "jump_off_contact";
    case SlaveEventType::kJump:
      return "jump";
    case SlaveEventType::kContactMade:
      return "contact_made";
    case SlaveEventType::kContactLost:
      return "contact_lost";
    case SlaveEventType::kNeckFormed:
      return "neck_formed";
    case SlaveEventType::kNeckRuptured:
      return "neck_ruptured";
    case SlaveEventType::kFoldReached:
      return "fold_reached";
  }
  return "unknown";
}

void PiezoStageParams::ValidateOrThrow() const {
  const common::Validator v("piezo_stage");
  v.Positive("natural_frequency", natural_frequency, "Hz");
  v.Positive("damping_ratio", damping_ratio, "");
}

void SlaveParams::ValidateOrThrow() const {
  tip_sample.ValidateOrThrow();
  cantilever.ValidateOrThrow();
  piezo.ValidateOrThrow();
}

std::unique_ptr<SlaveModel> MakeSlaveModel(SlaveModelKind kind, const SlaveParams& params,
                                           const DynamicSlaveOptions& dynamic_options) {
  if (kind == SlaveModelKind::kDynamic) return std::make_unique<DynamicSlave>(params, dynamic_options);
  return std::make_unique<QuasiStaticSlaveModel>(params);
}

}  // namespace nanoteleop::simulation
