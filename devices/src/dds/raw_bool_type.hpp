#pragma once
// std_msgs/msg/Bool as its raw byte. Fast CDR throws from inside Fast DDS's
// take when a boolean byte is neither 0 nor 1; reading the octet ourselves
// makes such a sample an input to validate (and count) at the edge instead
// of an exception in the middle of the middleware. Same wire format and type
// name as ROS 2's Bool, so it matches ROS 2 writers and readers.

#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <optional>

namespace lapsurgie::devices::dds {

/// ROS 2 std_msgs/msg/Bool: one octet, `data`, as sent.
struct RawBool {
  std::uint8_t data = 0;
  /// 0 → false, 1 → true; anything else is not a boolean.
  [[nodiscard]] std::optional<bool> value() const {
    if (data > 1) return std::nullopt;
    return data == 1;
  }
};

class RawBoolPubSubType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawBool;
  /// The DDS type name ROS 2 gives std_msgs/msg/Bool.
  static constexpr const char* kTypeName = "std_msgs::msg::dds_::Bool_";

  RawBoolPubSubType();
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace lapsurgie::devices::dds
