#include "liveview/view_messages.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace nanoteleop::liveview {
namespace {

using nlohmann::json;

json Vector(const std::array<double, 3>& v) { return json::array({v[0], v[1], v[2]}); }

json SceneJson(const SceneDescription& scene) {
  json path = json::array();
  for (const std::array<double, 2>& point : scene.fixture_path_m) path.push_back({point[0], point[1]});
  return {{"title", scene.title},
          {"tip_radius_m", scene.tip_radius_m},
          {"cantilever_stiffness_N_per_m", scene.cantilever_stiffness_N_per_m},
          {"particle_radius_m", scene.particle_radius_m},
          {"fixture_path_m", path}};
}

}  // namespace

std::string HelloMessage(const SceneDescription& scene, const RecordedFrames* recorded, const BrowserDriver* hand,
                         double frame_rate_Hz, std::size_t max_points) {
  json hello = {{"type", "hello"},
                {"version", 1},
                {"mode", recorded == nullptr ? "live" : "scrub"},
                {"frame_rate_Hz", frame_rate_Hz},
                {"scene", SceneJson(scene)}};
  if (hand != nullptr) {
    const scaling::WorkspaceBox& box = hand->limits().workspace;
    hello["hand"] = {{"device", hand->name()},
                     {"workspace_lower_m", {box.lower.x(), box.lower.y(), box.lower.z()}},
                     {"workspace_upper_m", {box.upper.x(), box.upper.y(), box.upper.z()}}};
  }
  if (recorded != nullptr && !recorded->frames.empty()) {
    const std::vector<live::LiveFrame>& frames = recorded->frames;
    const std::size_t points = std::max<std::size_t>(1, std::min(max_points, frames.size()));
    json time = json::array(), gap = json::array(), tip = json::array(), felt = json::array(),
         felt_x = json::array(), felt_y = json::array(), energy = json::array();
    for (std::size_t k = 0; k < points; ++k) {
      const std::size_t i = points == 1 ? 0 : k * (frames.size() - 1) / (points - 1);
      const session::SessionSample& s = frames[i].sample;
      time.push_back(s.time_s);
      gap.push_back(s.gap_m);
      tip.push_back(s.f_T_S[2]);
      felt.push_back(s.f_H_M[2]);
      felt_x.push_back(s.f_H_M[0]);
      felt_y.push_back(s.f_H_M[1]);
      energy.push_back(s.energy_observed_J[2]);
    }
    hello["run"] = {{"source", recorded->source},
                    {"frames", frames.size()},
                    {"start_time_s", frames.front().sample.time_s},
                    {"end_time_s", frames.back().sample.time_s},
                    {"series",
                     {{"time_s", time},
                      {"gap_m", gap},
                      {"tip_force_z_N", tip},
                      {"felt_force_x_N", felt_x},
                      {"felt_force_y_N", felt_y},
                      {"felt_force_z_N", felt},
                      {"energy_observed_z_J", energy}}}};
  }
  return hello.dump();
}

std::string FrameMessage(const live::LiveFrame& frame, std::int64_t index, bool playing) {
  const session::SessionSample& s = frame.sample;
  const live::LiveLoopTiming& t = frame.timing;
  const json message = {
      {"type", "frame"},
      {"index", index},
      {"playing", playing},
      {"sequence", s.sequence},
      {"time_s", s.time_s},
      {"hand_position_m", Vector(s.p_MH)},
      {"intended_hand_position_m", Vector(frame.p_intent_M)},
      {"felt_force_N", Vector(s.f_H_M)},
      {"stage_position_m", Vector(s.p_ST)},
      {"tip_force_N", Vector(s.f_T_S)},
      {"gap_m", s.gap_m},
      {"deflection_m", s.deflection_m},
      {"particle_position_m", json::array({s.p_PS[0], s.p_PS[1]})},
      {"push_force_N", s.push_force_N},
      {"fixture_force_N", Vector(s.f_fixture_M)},
      {"energy_observed_J", Vector(s.energy_observed_J)},
      {"contact", live::ContactStateName(frame.contact)},
      {"in_contact", s.in_contact},
      {"force_scale", frame.force_scale},
      {"position_scale", frame.position_scale},
      {"emergency_stop", frame.emergency_stop},
      {"dead_man_released", frame.dead_man_released},
      {"clutch_open", frame.clutch_open},
      {"link_up", frame.link_up},
      {"finished", frame.finished},
      {"loop",
       {{"period_s", t.period_s},
        {"ticks", t.ticks},
        {"overruns", t.overruns},
        {"deadline_misses", t.deadline_misses},
        {"last_tick_work_s", t.last_tick_work_s},
        {"max_lateness_s", t.max_lateness_s}}}};
  // NaN (a link age before the first message, say) is not JSON: nlohmann writes null, which the page shows as "–".
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool ParsePageMessage(std::string_view text, PageMessage& message) {
  const json parsed = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_object()) return false;
  const auto type = parsed.find("type");
  if (type == parsed.end() || !type->is_string()) return false;
  const std::string& name = type->get_ref<const std::string&>();
  if (name == "play" || name == "pause") {
    message.kind = name == "play" ? PageMessage::Kind::kPlay : PageMessage::Kind::kPause;
    return true;
  }
  if (name == "seek") {
    const auto index = parsed.find("index");
    if (index == parsed.end() || !index->is_number_integer()) return false;
    message.kind = PageMessage::Kind::kSeek;
    message.index = index->get<std::int64_t>();
    return true;
  }
  if (name == "hand") {
    const auto p = parsed.find("p_m");
    if (p == parsed.end() || !p->is_array() || p->size() != 3) return false;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(*p)[i].is_number() || !std::isfinite((*p)[i].get<double>())) return false;
      message.p_M[i] = (*p)[i].get<double>();
    }
    const auto buttons = parsed.find("buttons");
    message.buttons = buttons != parsed.end() && buttons->is_number_unsigned() ? buttons->get<std::uint32_t>() : 0u;
    message.kind = PageMessage::Kind::kHand;
    return true;
  }
  return false;
}

}  // namespace nanoteleop::liveview
