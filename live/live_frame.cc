#include "live/live_frame.h"

#include "common/enum_names.h"

namespace nanoteleop::live {

namespace {

constexpr common::NameTable<ContactState, 4> kContactStateNames = {{
    {ContactState::kFree, "free"},
    {ContactState::kAttractive, "attractive"},
    {ContactState::kContact, "contact"},
    {ContactState::kJumped, "jumped"},
}};

}  // namespace

ContactState ClassifyContact(const session::SessionSample& sample, double time_since_contact_s) noexcept {
  if (sample.in_contact || sample.neck_formed) {
    return time_since_contact_s < kJumpShown_s ? ContactState::kJumped : ContactState::kContact;
  }
  return sample.f_T_S[2] < -kAttractionThreshold_N ? ContactState::kAttractive : ContactState::kFree;
}

std::string_view ContactStateName(ContactState state) noexcept { return common::NameOf(kContactStateNames, state); }

}  // namespace nanoteleop::live
