#include "raw_bool_type.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

namespace lapsurgie::devices::dds {
namespace {

// Encapsulation (4 bytes) + the octet.
constexpr std::uint32_t kEncapsulation = 4;
constexpr std::uint32_t kSerialized = kEncapsulation + 1;

}  // namespace

RawBoolPubSubType::RawBoolPubSubType() {
  setName(kTypeName);
  m_typeSize = kSerialized + 3;  // room for the submessage alignment, as fastddsgen does
  m_isGetKeyDefined = false;
}

bool RawBoolPubSubType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* value = static_cast<const RawBool*>(data);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  payload->encapsulation = cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
  try {
    cdr.serialize_encapsulation();
    cdr << value->data;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  payload->length = static_cast<std::uint32_t>(cdr.getSerializedDataLength());
  return true;
}

bool RawBoolPubSubType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* value = static_cast<RawBool*>(data);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    payload->encapsulation = cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    cdr >> value->data;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;  // truncated or not CDR: Fast DDS drops the sample
  }
  return true;
}

std::function<std::uint32_t()> RawBoolPubSubType::getSerializedSizeProvider(void*) {
  return [] { return kSerialized; };
}

void* RawBoolPubSubType::createData() { return new RawBool(); }

void RawBoolPubSubType::deleteData(void* data) { delete static_cast<RawBool*>(data); }

bool RawBoolPubSubType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace lapsurgie::devices::dds
