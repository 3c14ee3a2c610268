#include "participants/bag/raw_type.h"

#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace evoloop::bag {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

// Where the payload pools start; they grow to the largest sample (PREALLOCATED_WITH_REALLOC).
constexpr uint32_t kInitialPayloadBytes = 4096;

}  // namespace

RawType::RawType(const std::string& type_name) {
  setName(type_name.c_str());
  m_typeSize = kInitialPayloadBytes;
  m_isGetKeyDefined = false;
  // No TypeObject: the names alone match, as with every evoloop participant.
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  if (bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<uint32_t>(bytes.size());
  // The header's second byte tells the byte order (00 00 big endian, 00 01 little endian).
  payload->encapsulation = bytes.size() >= 2 && (bytes[1] & 1) == 0 ? CDR_BE : CDR_LE;
  return true;
}

bool RawType::deserialize(SerializedPayload_t* payload, void* data) {
  static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawType::createData() { return new RawSample(); }

void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace evoloop::bag
