#pragma once
// Conversions between the skeleton core's values and the /human/skeleton and
// /human/skeleton_forecast messages (idl/skeleton.idl). Shared by skeleton_forecaster and
// skeleton_player; the only place that knows both.
#include <harc/msg/skeleton.hpp>

#include "harc/skeleton/forecaster.hpp"
#include "harc/skeleton/online.hpp"

#include <string>

namespace harc::skeleton {

/// Message → the online core's input (no validation here: OnlineForecaster::push does it).
RawSkeleton from_msg(const harc_msgs::msg::Skeleton& msg);
/// A recorded/generated frame → message; tracked = false when no joint is tracked.
harc_msgs::msg::Skeleton to_msg(const Frame& f, Time stamp, const std::string& frame_id,
                                std::uint32_t person_id);
/// Forecast → message: hypotheses most probable first, positions frame-major (frames × 25 × 3,
/// float, m), dt = 1/30 s, stamp of the last observed frame.
harc_msgs::msg::SkeletonForecast to_msg(const Forecast& f, const std_msgs::msg::Header& observed,
                                        std::uint32_t person_id, const std::string& method);

}  // namespace harc::skeleton
