#pragma once
// BVH channel names and the rule that turns a joint's rotation channels into
// an EulerOrder; shared by the reader and the writer so both agree exactly.

#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "motionsim/core/skeleton.h"
#include "motionsim/rotation/euler.h"

namespace motionsim::detail {

inline constexpr std::array<std::string_view, 6> kBvhChannelNames = {
    "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};

inline constexpr int kBvhMaxJoints = 10'000;
inline constexpr int kBvhMaxDepth = 1'000;

inline std::string_view bvh_channel_name(Channel channel) {
  return kBvhChannelNames[static_cast<int>(channel)];
}

inline bool is_position(Channel channel) { return static_cast<int>(channel) < 3; }

// 0 = X, 1 = Y, 2 = Z for both position and rotation channels.
inline int channel_axis(Channel channel) { return static_cast<int>(channel) % 3; }

inline Channel position_channel(int axis) { return static_cast<Channel>(axis); }
inline Channel rotation_channel(int axis) { return static_cast<Channel>(3 + axis); }

inline char ascii_lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

// Case-insensitive, since some exporters write XROTATION.
inline std::optional<Channel> parse_bvh_channel(std::string_view name) {
  for (int i = 0; i < 6; ++i) {
    const std::string_view expected = kBvhChannelNames[i];
    bool same = name.size() == expected.size();
    for (std::size_t c = 0; c < name.size() && same; ++c)
      same = ascii_lower(name[c]) == ascii_lower(expected[c]);
    if (same) return static_cast<Channel>(i);
  }
  return std::nullopt;
}

// The product order is the order of the rotation channels; axes without a
// channel (always 0 degrees) are appended in X, Y, Z order.
inline EulerOrder euler_order_from_channels(std::span<const Channel> channels) {
  std::array<char, 3> axes{};
  int count = 0;
  bool used[3] = {false, false, false};
  for (Channel channel : channels) {
    if (is_position(channel)) continue;
    const int axis = channel_axis(channel);
    if (!used[axis] && count < 3) {
      used[axis] = true;
      axes[count++] = static_cast<char>('X' + axis);
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!used[axis]) axes[count++] = static_cast<char>('X' + axis);
  }
  return *parse_euler_order(std::string_view(axes.data(), 3));
}

}  // namespace motionsim::detail
