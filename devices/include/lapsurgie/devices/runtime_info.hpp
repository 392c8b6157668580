#pragma once
// Versions of the device stack (Fast DDS, GStreamer) the console runs on.
// Plain C++: no Fast DDS or GStreamer type leaks out of devices.

#include <string>

namespace lapsurgie::devices {

struct DeviceStackInfo {
  std::string fastdds_version;    ///< Fast DDS the devices layer was built against
  bool fastdds_available = false; ///< its participant factory could be obtained
  std::string gstreamer_version;  ///< GStreamer library loaded at run time
};

DeviceStackInfo device_stack_info();

}  // namespace lapsurgie::devices
