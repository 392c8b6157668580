#include "security/documents.hpp"

#include <string_view>

namespace lapsurgie::devices::security::detail {
namespace {

// The console's default ROS names (devices/dds/dds_settings.hpp, TopicNames):
// prefix /lapsurgie, arms left/right, masters MTML/MTMR, console /console.
// DDS topic = "rt" + ROS name.
const std::vector<std::string>& console_published() {
  static const std::vector<std::string> topics{
      "rt/lapsurgie/*/servo_cp",       "rt/lapsurgie/*/jaw/servo_jp",
      "rt/lapsurgie/*/tool/setpoint_cp", "rt/lapsurgie/console/state",
      "rt/lapsurgie/robot/request"};
  return topics;
}

const std::vector<std::string>& robot_published() {
  static const std::vector<std::string> topics{
      "rt/lapsurgie/*/measured_cp",      "rt/lapsurgie/*/measured_js",
      "rt/lapsurgie/*/jaw/measured_js",  "rt/lapsurgie/*/tool/measured_cp",
      "rt/lapsurgie/robot/operating_state", "rt/lapsurgie/robot/bridge_state",
      "rt/lapsurgie/task/event"};  // the simulated task's events (docs/study.md)
  return topics;
}

// The dVRK's masters and pedals. Fast DDS matches with fnmatch() without
// FNM_PATHNAME: "rt/MTML/*" also covers rt/MTML/gripper/measured_js.
const std::vector<std::string>& dvrk_topics() {
  static const std::vector<std::string> topics{"rt/MTML/*", "rt/MTMR/*", "rt/console/*"};
  return topics;
}

// What any ROS 2 node needs to start: the graph topic of rmw_fastrtps and
// rmw_cyclonedds, rosout, parameter events, and its parameter services.
const std::vector<std::string>& infrastructure() {
  static const std::vector<std::string> topics{"ros_discovery_info", "rt/rosout",
                                               "rt/parameter_events", "rq/*", "rr/*"};
  return topics;
}

void append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

constexpr std::string_view domains_xml =
    "        <domains>\n"
    "          <id_range>\n"
    "            <min>0</min>\n"
    "            <max>232</max>\n"
    "          </id_range>\n"
    "        </domains>\n";

constexpr std::string_view role_marker = "<!-- lapsurgie-pki role: ";

void topics_xml(std::string& xml, const char* element, const std::vector<std::string>& topics) {
  xml += "        <";
  xml += element;
  xml += ">\n          <topics>\n";
  for (const auto& topic : topics) xml += "            <topic>" + topic + "</topic>\n";
  xml += "          </topics>\n        </";
  xml += element;
  xml += ">\n";
}

}  // namespace

RoleTopics role_topics(Role role) {
  RoleTopics topics;
  switch (role) {
    case Role::console:
      append(topics.publish, console_published());
      append(topics.subscribe, dvrk_topics());
      append(topics.subscribe, robot_published());
      // Its own commands too: the session recorder reads them as on the
      // wire (docs/recording.md); the console learns nothing it did not send.
      append(topics.subscribe, console_published());
      break;
    case Role::robot:
      append(topics.publish, robot_published());
      append(topics.subscribe, console_published());
      break;
    case Role::dvrk:
      append(topics.publish, dvrk_topics());
      append(topics.subscribe, dvrk_topics());
      break;
  }
  append(topics.publish, infrastructure());
  append(topics.subscribe, infrastructure());
  return topics;
}

std::string governance_xml() {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
      "    xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_governance.xsd\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n";
  xml += domains_xml;
  xml +=
      "        <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      "        <enable_join_access_control>true</enable_join_access_control>\n"
      "        <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      "        <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      "        <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
      "        <topic_access_rules>\n"
      "          <topic_rule>\n"
      "            <topic_expression>*</topic_expression>\n"
      "            <enable_discovery_protection>true</enable_discovery_protection>\n"
      "            <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      "            <enable_read_access_control>true</enable_read_access_control>\n"
      "            <enable_write_access_control>true</enable_write_access_control>\n"
      "            <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
      "            <data_protection_kind>ENCRYPT</data_protection_kind>\n"
      "          </topic_rule>\n"
      "        </topic_access_rules>\n"
      "    </domain_rule>\n"
      "  </domain_access_rules>\n"
      "</dds>\n";
  return xml;
}

std::string permissions_xml(const std::string& enclave, Role role, const std::string& not_before,
                            const std::string& not_after) {
  const RoleTopics topics = role_topics(role);
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += std::string(role_marker) + role_name(role) + " -->\n";
  xml +=
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
      "    xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n";
  xml += "    <grant name=\"/" + enclave + "\">\n";
  xml += "      <subject_name>CN=/" + enclave + "</subject_name>\n";
  xml += "      <validity>\n";
  xml += "        <not_before>" + not_before + "</not_before>\n";
  xml += "        <not_after>" + not_after + "</not_after>\n";
  xml += "      </validity>\n";
  xml += "      <allow_rule>\n";
  xml += domains_xml;
  topics_xml(xml, "publish", topics.publish);
  topics_xml(xml, "subscribe", topics.subscribe);
  xml += "      </allow_rule>\n";
  xml += "      <default>DENY</default>\n";
  xml += "    </grant>\n  </permissions>\n</dds>\n";
  return xml;
}

std::optional<Role> role_of_permissions(const std::string& xml) {
  const auto start = xml.find(role_marker);
  if (start == std::string::npos) return std::nullopt;
  const auto begin = start + role_marker.size();
  const auto end = xml.find(' ', begin);
  if (end == std::string::npos) return std::nullopt;
  return role_from(std::string_view(xml).substr(begin, end - begin));
}

std::string subject_of_permissions(const std::string& xml) {
  constexpr std::string_view open = "<subject_name>";
  const auto start = xml.find(open);
  if (start == std::string::npos) return {};
  const auto begin = start + open.size();
  const auto end = xml.find("</subject_name>", begin);
  return end == std::string::npos ? std::string() : xml.substr(begin, end - begin);
}

}  // namespace lapsurgie::devices::security::detail
