// The DDS-Security keystore (lapsurgie_security): layout and modes, the
// certificate chain, the S/MIME signatures, the refusals, add/revoke/list and
// the roles' permissions. Checked with OpenSSL directly and with fnmatch as
// Fast DDS 2.9 matches topic expressions on Linux (fnmatch, FNM_NOESCAPE).
// No randomness is used by the tests (keys and serials come from OpenSSL).

#include <fnmatch.h>
#include <gtest/gtest.h>
#include <openssl/bio.h>
#include <openssl/ec.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lapsurgie/devices/security/keystore.hpp"

namespace security = lapsurgie::devices::security;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
}

unsigned mode_of(const fs::path& path) {
  struct stat st{};
  EXPECT_EQ(::lstat(path.c_str(), &st), 0) << path;
  return st.st_mode & 07777;
}

struct X509Deleter { void operator()(X509* p) const { X509_free(p); } };
using Cert = std::unique_ptr<X509, X509Deleter>;

Cert load_cert(const fs::path& path) {
  const std::string text = read(path);
  BIO* bio = BIO_new_mem_buf(text.data(), static_cast<int>(text.size()));
  Cert cert(PEM_read_bio_X509(bio, nullptr, nullptr, nullptr));
  BIO_free(bio);
  return cert;
}

// As Fast DDS's PKIDH does.
bool chain_verifies(X509* cert, X509* ca) {
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, ca);
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  X509_STORE_CTX_init(ctx, store, cert, nullptr);
  X509_STORE_CTX_set_flags(ctx, X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
  const bool ok = X509_verify_cert(ctx) == 1;
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  return ok;
}

// As Fast DDS's Permissions.cpp (load_signed_file) does; the signed text or nullopt.
std::optional<std::string> smime_verifies(const std::string& smime, X509* ca) {
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, ca);
  BIO* in = BIO_new_mem_buf(smime.data(), static_cast<int>(smime.size()));
  BIO* indata = nullptr;
  PKCS7* p7 = SMIME_read_PKCS7(in, &indata);
  std::optional<std::string> result;
  if (p7 != nullptr) {
    BIO* out = BIO_new(BIO_s_mem());
    if (PKCS7_verify(p7, nullptr, store, indata, out, PKCS7_TEXT) == 1) {
      char* data = nullptr;
      const long n = BIO_get_mem_data(out, &data);
      result = std::string(data, static_cast<std::size_t>(n));
    }
    BIO_free(out);
    PKCS7_free(p7);
  }
  BIO_free(indata);
  BIO_free(in);
  X509_STORE_free(store);
  return result;
}

std::string subject(X509* cert) {
  BIO* bio = BIO_new(BIO_s_mem());
  X509_NAME_print_ex(bio, X509_get_subject_name(cert), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  std::string text(data, static_cast<std::size_t>(n));
  BIO_free(bio);
  return text;
}

std::string without_cr(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  return text;
}

// The <topic>s of the first <element> … </element> of a permissions document.
std::vector<std::string> topics_of(const std::string& xml, const std::string& element) {
  std::vector<std::string> topics;
  const auto begin = xml.find("<" + element + ">");
  const auto end = xml.find("</" + element + ">");
  if (begin == std::string::npos || end == std::string::npos) return topics;
  const std::string part = xml.substr(begin, end - begin);
  for (auto at = part.find("<topic>"); at != std::string::npos; at = part.find("<topic>", at)) {
    at += 7;
    topics.push_back(part.substr(at, part.find("</topic>", at) - at));
  }
  return topics;
}

bool allowed(const std::vector<std::string>& patterns, const std::string& topic) {
  for (const auto& pattern : patterns)
    if (::fnmatch(pattern.c_str(), topic.c_str(), FNM_NOESCAPE) == 0) return true;
  return false;
}

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* tmp = std::getenv("TMPDIR");
    std::string base = std::string(tmp != nullptr ? tmp : "/tmp") + "/lapsurgie-pki-test-XXXXXX";
    ASSERT_NE(::mkdtemp(base.data()), nullptr);
    root_ = base;
    keystore_ = root_ / "ks";
  }
  void TearDown() override { fs::remove_all(root_); }
  void init() { ASSERT_TRUE(security::init_keystore(keystore_.string())); }
  fs::path enclave(const std::string& name) const { return keystore_ / "enclaves" / name; }

  fs::path root_, keystore_;
};

TEST_F(KeystoreTest, InitMakesTheLayoutWithItsModes) {
  init();
  EXPECT_EQ(mode_of(keystore_ / "private"), 0700u);
  for (const char* key : {"private/identity_ca.key.pem", "private/permissions_ca.key.pem"})
    EXPECT_EQ(mode_of(keystore_ / key), 0600u) << key;
  for (const char* file : {"public/ca.cert.pem", "public/identity_ca.cert.pem",
                           "public/permissions_ca.cert.pem", "private/ca.key.pem",
                           "enclaves/governance.xml", "enclaves/governance.p7s"})
    EXPECT_TRUE(fs::is_regular_file(keystore_ / file)) << file;
  EXPECT_EQ(read(keystore_ / "public/ca.cert.pem"), read(keystore_ / "public/identity_ca.cert.pem"));
  EXPECT_NE(read(keystore_ / "public/identity_ca.cert.pem"),
            read(keystore_ / "public/permissions_ca.cert.pem"));
  for (auto name : security::default_enclaves) {
    const fs::path dir = enclave(std::string(name));
    for (const char* file : {"cert.pem", "key.pem", "identity_ca.cert.pem",
                             "permissions_ca.cert.pem", "governance.p7s", "permissions.xml",
                             "permissions.p7s"}) {
      EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / file))) << dir / file;
    }
    EXPECT_EQ(mode_of(dir / "key.pem"), 0600u);
    EXPECT_EQ(read(dir / "governance.p7s"), read(keystore_ / "enclaves/governance.p7s"));
    EXPECT_EQ(read(dir / "permissions_ca.cert.pem"),
              read(keystore_ / "public/permissions_ca.cert.pem"));
  }
}

TEST_F(KeystoreTest, EnclaveCertificatesChainToTheIdentityCaOnly) {
  init();
  Cert identity_ca = load_cert(keystore_ / "public/identity_ca.cert.pem");
  Cert permissions_ca = load_cert(keystore_ / "public/permissions_ca.cert.pem");
  ASSERT_TRUE(identity_ca && permissions_ca);
  EXPECT_EQ(X509_check_ca(identity_ca.get()), 1);
  EXPECT_EQ(X509_check_ca(permissions_ca.get()), 1);
  for (auto name : security::default_enclaves) {
    Cert cert = load_cert(enclave(std::string(name)) / "cert.pem");
    ASSERT_TRUE(cert);
    EXPECT_EQ(subject(cert.get()), "CN=/" + std::string(name));
    EXPECT_EQ(X509_check_ca(cert.get()), 0);
    EXPECT_EQ(X509_get_signature_nid(cert.get()), NID_ecdsa_with_SHA256);
    EVP_PKEY* key = X509_get0_pubkey(cert.get());
    char curve[64] = {};
    size_t length = 0;
    ASSERT_EQ(EVP_PKEY_get_utf8_string_param(key, "group", curve, sizeof curve, &length), 1);
    EXPECT_STREQ(curve, "prime256v1");
    const int days_valid = [&] {
      int days = 0, seconds = 0;
      ASN1_TIME_diff(&days, &seconds, X509_get0_notBefore(cert.get()), X509_get0_notAfter(cert.get()));
      return days;
    }();
    EXPECT_GE(days_valid, 3650);
    EXPECT_TRUE(chain_verifies(cert.get(), identity_ca.get())) << name;
    EXPECT_FALSE(chain_verifies(cert.get(), permissions_ca.get())) << name;
  }
}

TEST_F(KeystoreTest, DocumentsAreSignedByThePermissionsCa) {
  init();
  Cert identity_ca = load_cert(keystore_ / "public/identity_ca.cert.pem");
  Cert permissions_ca = load_cert(keystore_ / "public/permissions_ca.cert.pem");
  const std::string governance = read(keystore_ / "enclaves/governance.p7s");
  EXPECT_NE(governance.find("multipart/signed"), std::string::npos);
  auto content = smime_verifies(governance, permissions_ca.get());
  ASSERT_TRUE(content);
  EXPECT_EQ(without_cr(*content), read(keystore_ / "enclaves/governance.xml"));
  EXPECT_FALSE(smime_verifies(governance, identity_ca.get()));
  for (auto name : security::default_enclaves) {
    const std::string signed_permissions = read(enclave(std::string(name)) / "permissions.p7s");
    auto permissions = smime_verifies(signed_permissions, permissions_ca.get());
    ASSERT_TRUE(permissions) << name;
    EXPECT_EQ(without_cr(*permissions), read(enclave(std::string(name)) / "permissions.xml"));
    // One changed character of the signed text: the signature no longer holds.
    std::string tampered = signed_permissions;
    const auto at = tampered.find("<default>DENY</default>");
    ASSERT_NE(at, std::string::npos);
    tampered.replace(at, 23, "<default>ALLOW</default");
    EXPECT_FALSE(smime_verifies(tampered, permissions_ca.get())) << name;
  }
}

TEST_F(KeystoreTest, GovernanceEncryptsEverythingOnDomains0To232) {
  init();
  const std::string xml = read(keystore_ / "enclaves/governance.xml");
  for (const char* rule :
       {"<min>0</min>", "<max>232</max>",
        "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
        "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
        "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>",
        "<topic_expression>*</topic_expression>",
        "<enable_read_access_control>true</enable_read_access_control>",
        "<enable_write_access_control>true</enable_write_access_control>",
        "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>"})
    EXPECT_NE(xml.find(rule), std::string::npos) << rule;
}

TEST_F(KeystoreTest, InitRefusesAnExistingKeystore) {
  init();
  const std::string before = read(keystore_ / "public/identity_ca.cert.pem");
  auto again = security::init_keystore(keystore_.string());
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find(keystore_.string()), std::string::npos)
      << again.error().message;
  EXPECT_NE(again.error().message.find("already holds a keystore"), std::string::npos);
  EXPECT_EQ(read(keystore_ / "public/identity_ca.cert.pem"), before);
}

TEST_F(KeystoreTest, AddListRevoke) {
  init();
  ASSERT_TRUE(security::add_enclave(keystore_.string(), "g1_bridge", security::Role::robot));
  EXPECT_FALSE(security::add_enclave(keystore_.string(), "g1_bridge", security::Role::robot));
  EXPECT_FALSE(security::add_enclave(keystore_.string(), "../evil", security::Role::robot));
  EXPECT_FALSE(security::add_enclave((root_ / "none").string(), "x", security::Role::robot));
  auto listed = security::list_enclaves(keystore_.string());
  ASSERT_TRUE(listed);
  ASSERT_EQ(listed->size(), 4u);
  const std::vector<std::string> names{"console", "dvrk", "g1_bridge", "robot"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& e = (*listed)[i];
    EXPECT_EQ(e.name, names[i]);
    EXPECT_TRUE(e.verified) << e.name << ": " << e.problem;
    EXPECT_EQ(e.subject, "CN=/" + names[i]);
    EXPECT_FALSE(e.serial.empty());
    EXPECT_EQ(e.not_after.size(), 20u) << e.not_after;
  }
  EXPECT_EQ((*listed)[2].role, security::Role::robot);
  EXPECT_EQ((*listed)[1].role, security::Role::dvrk);

  auto revoked = security::revoke_enclave(keystore_.string(), "g1_bridge");
  ASSERT_TRUE(revoked);
  EXPECT_FALSE(fs::exists(enclave("g1_bridge")));
  const std::string record = read(keystore_ / "revoked.txt");
  EXPECT_NE(record.find("serial=" + (*listed)[2].serial), std::string::npos) << record;
  EXPECT_NE(record.find("subject=CN=/g1_bridge"), std::string::npos) << record;
  EXPECT_FALSE(security::revoke_enclave(keystore_.string(), "g1_bridge"));
  listed = security::list_enclaves(keystore_.string());
  ASSERT_TRUE(listed);
  EXPECT_EQ(listed->size(), 3u);
}

TEST_F(KeystoreTest, ListReportsAnEditedPermissionsDocument) {
  init();
  std::string xml = read(enclave("dvrk") / "permissions.xml");
  xml.replace(xml.find("rt/MTML/*"), 9, "rt/*");
  write(enclave("dvrk") / "permissions.xml", xml);
  auto listed = security::list_enclaves(keystore_.string());
  ASSERT_TRUE(listed);
  for (const auto& e : *listed) {
    EXPECT_EQ(e.verified, e.name != "dvrk") << e.name;
    if (e.name == "dvrk") EXPECT_NE(e.problem.find("permissions"), std::string::npos) << e.problem;
  }
}

TEST_F(KeystoreTest, EnclaveFilesAreAbsoluteAndTheKeyPrivate) {
  init();
  auto files = security::enclave_files(keystore_.string(), "/dvrk");
  ASSERT_TRUE(files) << files.error().message;
  for (const std::string* path : {&files->identity_ca, &files->cert, &files->key,
                                  &files->permissions_ca, &files->governance, &files->permissions}) {
    EXPECT_TRUE(fs::path(*path).is_absolute()) << *path;
    EXPECT_TRUE(fs::is_regular_file(*path)) << *path;
  }
  EXPECT_EQ(fs::path(files->key).filename(), "key.pem");
  ::chmod(files->key.c_str(), 0644);
  auto exposed = security::enclave_files(keystore_.string(), "dvrk");
  ASSERT_FALSE(exposed);
  EXPECT_NE(exposed.error().message.find("0600"), std::string::npos);
  fs::remove(enclave("robot") / "permissions.p7s");
  EXPECT_FALSE(security::enclave_files(keystore_.string(), "robot"));
  EXPECT_FALSE(security::enclave_files(keystore_.string(), "nobody"));
}

TEST_F(KeystoreTest, GrantsNameTheCertificateSubject) {
  init();
  for (auto name : security::default_enclaves) {
    const std::string xml = read(enclave(std::string(name)) / "permissions.xml");
    Cert cert = load_cert(enclave(std::string(name)) / "cert.pem");
    EXPECT_NE(xml.find("<grant name=\"/" + std::string(name) + "\">"), std::string::npos);
    EXPECT_NE(xml.find("<subject_name>" + subject(cert.get()) + "</subject_name>"),
              std::string::npos);
    EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
    EXPECT_NE(xml.find("<not_before>"), std::string::npos);
  }
}

TEST_F(KeystoreTest, EachRoleMayPublishOnlyItsOwnTopics) {
  init();
  ASSERT_TRUE(security::add_enclave(keystore_.string(), "g1_bridge", security::Role::robot));
  auto permissions = [&](const std::string& name) { return read(enclave(name) / "permissions.xml"); };
  const std::vector<std::string> console_topics{
      "rt/lapsurgie/left/servo_cp", "rt/lapsurgie/right/servo_cp",
      "rt/lapsurgie/left/jaw/servo_jp", "rt/lapsurgie/right/tool/setpoint_cp",
      "rt/lapsurgie/console/state", "rt/lapsurgie/robot/request"};
  const std::vector<std::string> robot_topics{
      "rt/lapsurgie/left/measured_cp", "rt/lapsurgie/right/measured_js",
      "rt/lapsurgie/left/jaw/measured_js", "rt/lapsurgie/right/tool/measured_cp",
      "rt/lapsurgie/robot/operating_state", "rt/lapsurgie/robot/bridge_state",
      "rt/lapsurgie/task/event"};
  const std::vector<std::string> dvrk_topics{
      "rt/MTML/measured_cp", "rt/MTMR/measured_cp", "rt/MTML/gripper/measured_js",
      "rt/MTMR/gripper/measured_js", "rt/console/clutch", "rt/console/operator_present",
      "rt/console/camera", "rt/console/teleop/enable"};
  const std::vector<std::string> infrastructure{
      "ros_discovery_info", "rt/rosout", "rt/parameter_events",
      "rq/dvrk_console/get_parametersRequest", "rr/dvrk_console/get_parametersReply"};
  struct Expectation {
    std::string enclave;
    const std::vector<std::string>* publishes;
    std::vector<const std::vector<std::string>*> subscribes, never_publishes;
  };
  const std::vector<Expectation> expectations{
      {"console", &console_topics, {&robot_topics, &dvrk_topics}, {&robot_topics, &dvrk_topics}},
      {"robot", &robot_topics, {&console_topics}, {&console_topics, &dvrk_topics}},
      {"g1_bridge", &robot_topics, {&console_topics}, {&console_topics, &dvrk_topics}},
      {"dvrk", &dvrk_topics, {&dvrk_topics}, {&console_topics, &robot_topics}}};
  for (const auto& e : expectations) {
    const std::string xml = permissions(e.enclave);
    const auto publish = topics_of(xml, "publish");
    const auto subscribe = topics_of(xml, "subscribe");
    ASSERT_FALSE(publish.empty()) << e.enclave;
    for (const auto& topic : *e.publishes) EXPECT_TRUE(allowed(publish, topic)) << e.enclave << " " << topic;
    for (const auto* list : e.subscribes)
      for (const auto& topic : *list) EXPECT_TRUE(allowed(subscribe, topic)) << e.enclave << " " << topic;
    for (const auto* list : e.never_publishes)
      for (const auto& topic : *list) EXPECT_FALSE(allowed(publish, topic)) << e.enclave << " " << topic;
    for (const auto& topic : infrastructure) {
      EXPECT_TRUE(allowed(publish, topic)) << e.enclave << " " << topic;
      EXPECT_TRUE(allowed(subscribe, topic)) << e.enclave << " " << topic;
    }
  }
  // The dVRK may not even read the robot's commands or state.
  const auto dvrk_subscribe = topics_of(permissions("dvrk"), "subscribe");
  EXPECT_FALSE(allowed(dvrk_subscribe, "rt/lapsurgie/left/servo_cp"));
  EXPECT_FALSE(allowed(dvrk_subscribe, "rt/lapsurgie/left/measured_cp"));
}

TEST(KeystoreRoles, NamesRoundTrip) {
  for (auto role : {security::Role::console, security::Role::robot, security::Role::dvrk})
    EXPECT_EQ(security::role_from(security::role_name(role)), role);
  EXPECT_FALSE(security::role_from("surgeon"));
}

}  // namespace
