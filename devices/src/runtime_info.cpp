#include "lapsurgie/devices/runtime_info.hpp"

#include <gst/gst.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/config.h>
#include <memory>

namespace lapsurgie::devices {

DeviceStackInfo device_stack_info() {
  DeviceStackInfo info;
  info.fastdds_version = FASTRTPS_VERSION_STR;
  info.fastdds_available =
      eprosima::fastdds::dds::DomainParticipantFactory::get_instance() != nullptr;
  // gst_version_string() needs no gst_init(); the string is owned by the caller.
  const std::unique_ptr<gchar, decltype(&g_free)> version(gst_version_string(), &g_free);
  info.gstreamer_version = version ? version.get() : "unknown";
  return info;
}

}  // namespace lapsurgie::devices
