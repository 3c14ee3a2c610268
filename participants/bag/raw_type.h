#ifndef EVOLOOP_PARTICIPANTS_BAG_RAW_TYPE_H_
#define EVOLOOP_PARTICIPANTS_BAG_RAW_TYPE_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace evoloop::bag {

// A sample as it travels: the serialized payload, its 4-byte encapsulation header included.
struct RawSample {
  std::vector<uint8_t> bytes;
};

// Any type, known only by its name: serialize and deserialize copy the payload bytes as they
// are, so a recorder needs no generated code and a player sends exactly what was recorded.
// Unkeyed (every evoloop and ROS 2 message type is), unbounded, not plain.
class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(const std::string& type_name);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override;
};

}  // namespace evoloop::bag

#endif  // EVOLOOP_PARTICIPANTS_BAG_RAW_TYPE_H_
