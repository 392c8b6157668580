#include "lapsurgie/devices/security/keystore.hpp"

#include <openssl/x509.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "security/documents.hpp"
#include "security/openssl_util.hpp"

namespace lapsurgie::devices::security {
namespace fs = std::filesystem;
using namespace detail;

namespace {

constexpr unsigned public_mode = 0644;
constexpr unsigned private_mode = 0600;
constexpr unsigned directory_mode = 0755;
constexpr unsigned private_directory_mode = 0700;

std::string path_in(const std::string& dir, const std::string& relative) {
  return (fs::path(dir) / relative).string();
}
std::string enclave_dir(const std::string& dir, const std::string& name) {
  return path_in(dir, "enclaves/" + name);
}

bool valid_enclave_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

Error name_error(const std::string& name) {
  return Error{"enclave name '" + name +
               "' refused: it must be 1-64 characters of A-Z, a-z, 0-9 and '_' "
               "(the ROS enclave is /<name>)"};
}

std::string without_cr(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  return text;
}

struct Ca {
  Cert cert;
  Key key;
};

Expected<Ca> load_ca(const std::string& dir, const std::string& which) {
  auto cert = read_certificate(path_in(dir, "public/" + which + ".cert.pem"));
  if (!cert) return cert.error();
  auto key = read_key(path_in(dir, "private/" + which + ".key.pem"));
  if (!key) return key.error();
  return Ca{std::move(cert).value(), std::move(key).value()};
}

Expected<Ca> create_ca(const std::string& dir, const std::string& which,
                       const std::string& common_name) {
  auto key = generate_key();
  if (!key) return key.error();
  auto cert = make_certificate(key->get(), common_name, true, nullptr, nullptr);
  if (!cert) return cert.error();
  if (auto ok = write_new_file(path_in(dir, "private/" + which + ".key.pem"), to_pem(key->get()),
                               private_mode);
      !ok)
    return ok.error();
  if (auto ok = write_new_file(path_in(dir, "public/" + which + ".cert.pem"), to_pem(cert->get()),
                               public_mode);
      !ok)
    return ok.error();
  return Ca{std::move(cert).value(), std::move(key).value()};
}

Expected<bool> sign_to(const std::string& xml, const std::string& xml_path,
                       const std::string& p7s_path, const Ca& permissions_ca) {
  if (auto ok = write_new_file(xml_path, xml, public_mode); !ok) return ok;
  auto signed_text = smime_sign(xml, permissions_ca.cert.get(), permissions_ca.key.get());
  if (!signed_text) return Error{p7s_path + ": " + signed_text.error().message};
  return write_new_file(p7s_path, *signed_text, public_mode);
}

Expected<bool> copy_file_to(const std::string& from, const std::string& to) {
  auto text = read_file(from);
  if (!text) return text.error();
  return write_new_file(to, *text, public_mode);
}

Expected<bool> build_enclave(const std::string& dir, const std::string& name, Role role) {
  auto identity_ca = load_ca(dir, "identity_ca");
  if (!identity_ca) return identity_ca.error();
  auto permissions_ca = load_ca(dir, "permissions_ca");
  if (!permissions_ca) return permissions_ca.error();
  const std::string out = enclave_dir(dir, name);
  if (auto ok = make_directory(out, directory_mode); !ok) return ok;
  auto key = generate_key();
  if (!key) return key.error();
  auto cert = make_certificate(key->get(), "/" + name, false, identity_ca->cert.get(),
                               identity_ca->key.get());
  if (!cert) return cert.error();
  const std::pair<std::string, std::string> copies[] = {
      {"public/identity_ca.cert.pem", "identity_ca.cert.pem"},
      {"public/permissions_ca.cert.pem", "permissions_ca.cert.pem"},
      {"enclaves/governance.p7s", "governance.p7s"}};
  for (const auto& [from, to] : copies)
    if (auto ok = copy_file_to(path_in(dir, from), path_in(out, to)); !ok) return ok;
  if (auto ok = write_new_file(path_in(out, "key.pem"), to_pem(key->get()), private_mode); !ok)
    return ok;
  if (auto ok = write_new_file(path_in(out, "cert.pem"), to_pem(cert->get()), public_mode); !ok)
    return ok;
  const std::string xml =
      permissions_xml(name, role, iso_time(X509_get0_notBefore(cert->get()), false),
                      iso_time(X509_get0_notAfter(cert->get()), false));
  return sign_to(xml, path_in(out, "permissions.xml"), path_in(out, "permissions.p7s"),
                 *permissions_ca);
}

Expected<bool> require_keystore(const std::string& dir) {
  if (!is_keystore(dir))
    return Error{dir + ": not a keystore (public/identity_ca.cert.pem, public/permissions_ca.cert.pem "
                       "or enclaves/governance.p7s missing; create one with `lapsurgie-pki init`)"};
  return true;
}

// Verifies what Fast DDS will verify, and the copies against the keystore's.
std::string check_enclave(const std::string& dir, const std::string& name, X509* cert) {
  const std::string out = enclave_dir(dir, name);
  auto identity_ca = read_certificate(path_in(dir, "public/identity_ca.cert.pem"));
  if (!identity_ca) return identity_ca.error().message;
  if (auto ok = verify_chain(cert, identity_ca->get()); !ok)
    return path_in(out, "cert.pem") + ": " + ok.error().message;
  auto key = read_key(path_in(out, "key.pem"));
  if (!key) return key.error().message;
  if (X509_check_private_key(cert, key->get()) != 1)
    return path_in(out, "key.pem") + ": not the key of cert.pem";
  for (const char* copy : {"identity_ca.cert.pem", "permissions_ca.cert.pem"}) {
    auto mine = read_file(path_in(out, copy));
    auto theirs = read_file(path_in(dir, std::string("public/") + copy));
    if (!mine || !theirs || *mine != *theirs)
      return path_in(out, copy) + ": differs from the keystore's public/" + copy;
  }
  auto permissions_ca = read_certificate(path_in(dir, "public/permissions_ca.cert.pem"));
  if (!permissions_ca) return permissions_ca.error().message;
  const std::pair<std::string, std::string> documents[] = {
      {path_in(out, "governance.p7s"), path_in(dir, "enclaves/governance.xml")},
      {path_in(out, "permissions.p7s"), path_in(out, "permissions.xml")}};
  for (const auto& [p7s, xml] : documents) {
    auto smime = read_file(p7s);
    if (!smime) return smime.error().message;
    auto content = smime_verify(*smime, permissions_ca->get());
    if (!content) return p7s + ": " + content.error().message;
    auto plain = read_file(xml);
    if (!plain) return plain.error().message;
    if (without_cr(*content) != without_cr(*plain)) return p7s + ": does not sign " + xml;
  }
  auto permissions = read_file(path_in(out, "permissions.xml"));
  const std::string subject = subject_rfc2253(cert);
  if (subject_of_permissions(*permissions) != subject)
    return path_in(out, "permissions.xml") + ": subject_name '" +
           subject_of_permissions(*permissions) + "' is not the certificate's '" + subject + "'";
  return {};
}

EnclaveInfo inspect(const std::string& dir, const std::string& name) {
  EnclaveInfo info;
  info.name = name;
  const std::string out = enclave_dir(dir, name);
  auto permissions = read_file(path_in(out, "permissions.xml"));
  std::optional<Role> role = permissions ? role_of_permissions(*permissions) : std::nullopt;
  if (role) info.role = *role;
  auto cert = read_certificate(path_in(out, "cert.pem"));
  if (!cert) {
    info.problem = cert.error().message;
    return info;
  }
  info.subject = subject_rfc2253(cert->get());
  info.serial = serial_hex(cert->get());
  info.not_after = iso_time(X509_get0_notAfter(cert->get()), true);
  info.problem = check_enclave(dir, name, cert->get());
  if (info.problem.empty() && !role)
    info.problem = path_in(out, "permissions.xml") + ": no lapsurgie-pki role recorded";
  info.verified = info.problem.empty();
  return info;
}

std::string now_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

}  // namespace

std::string role_name(Role role) {
  switch (role) {
    case Role::console: return "console";
    case Role::robot: return "robot";
    case Role::dvrk: return "dvrk";
  }
  return "console";
}

std::optional<Role> role_from(std::string_view name) {
  if (name == "console") return Role::console;
  if (name == "robot") return Role::robot;
  if (name == "dvrk") return Role::dvrk;
  return std::nullopt;
}

bool is_keystore(const std::string& dir) {
  std::error_code ec;
  for (const char* marker : {"public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
                             "private/identity_ca.key.pem", "private/permissions_ca.key.pem",
                             "enclaves/governance.p7s"})
    if (fs::exists(fs::path(dir) / marker, ec)) return true;
  return false;
}

Expected<bool> init_keystore(const std::string& dir) {
  std::error_code ec;
  for (const char* part : {"public", "private", "enclaves"})
    if (fs::exists(fs::path(dir) / part, ec))
      return Error{dir + ": already holds a keystore (or part of one: " + part +
                   "/ exists); refusing to overwrite it. Use a new directory."};
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create (" + ec.message() + ")"};
  if (auto ok = make_directory(path_in(dir, "public"), directory_mode); !ok) return ok;
  if (auto ok = make_directory(path_in(dir, "private"), private_directory_mode); !ok) return ok;
  if (auto ok = make_directory(path_in(dir, "enclaves"), directory_mode); !ok) return ok;
  auto identity_ca = create_ca(dir, "identity_ca", "LapSurgie Identity CA");
  if (!identity_ca) return identity_ca.error();
  auto permissions_ca = create_ca(dir, "permissions_ca", "LapSurgie Permissions CA");
  if (!permissions_ca) return permissions_ca.error();
  // SROS2's tools read ca.cert.pem/ca.key.pem: the identity CA.
  fs::create_symlink("identity_ca.cert.pem", fs::path(dir) / "public/ca.cert.pem", ec);
  if (!ec) fs::create_symlink("identity_ca.key.pem", fs::path(dir) / "private/ca.key.pem", ec);
  if (ec) return Error{dir + ": cannot link ca.cert.pem/ca.key.pem (" + ec.message() + ")"};
  if (auto ok = sign_to(governance_xml(), path_in(dir, "enclaves/governance.xml"),
                        path_in(dir, "enclaves/governance.p7s"), *permissions_ca);
      !ok)
    return ok;
  for (std::string_view name : default_enclaves)
    if (auto ok = add_enclave(dir, std::string(name), *role_from(name)); !ok) return ok;
  return true;
}

Expected<bool> add_enclave(const std::string& dir, const std::string& name, Role role) {
  if (!valid_enclave_name(name)) return name_error(name);
  if (auto ok = require_keystore(dir); !ok) return ok;
  const std::string out = enclave_dir(dir, name);
  std::error_code ec;
  if (fs::exists(out, ec))
    return Error{out + ": enclave '" + name + "' exists; revoke it first to replace it"};
  auto built = build_enclave(dir, name, role);
  if (!built) fs::remove_all(out, ec);  // no half-made enclave
  return built;
}

Expected<EnclaveInfo> revoke_enclave(const std::string& dir, const std::string& name) {
  if (!valid_enclave_name(name)) return name_error(name);
  if (auto ok = require_keystore(dir); !ok) return ok.error();
  const std::string out = enclave_dir(dir, name);
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return Error{out + ": no enclave '" + name + "' to revoke"};
  EnclaveInfo info = inspect(dir, name);
  if (info.serial.empty()) return Error{info.problem + " (revocation needs its serial)"};
  const std::string record = path_in(dir, "revoked.txt");
  {
    std::ofstream file(record, std::ios::app);
    file << now_utc() << " serial=" << info.serial << " subject=" << info.subject
         << " enclave=" << name << " role=" << role_name(info.role) << '\n';
    if (!file) return Error{record + ": cannot append (" + std::strerror(errno) + ")"};
  }
  fs::remove_all(out, ec);
  if (ec) return Error{out + ": cannot remove (" + ec.message() + ")"};
  return info;
}

Expected<std::vector<EnclaveInfo>> list_enclaves(const std::string& dir) {
  if (auto ok = require_keystore(dir); !ok) return ok.error();
  std::vector<EnclaveInfo> enclaves;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(path_in(dir, "enclaves"), ec))
    if (entry.is_directory()) enclaves.push_back(inspect(dir, entry.path().filename().string()));
  if (ec) return Error{path_in(dir, "enclaves") + ": cannot list (" + ec.message() + ")"};
  std::sort(enclaves.begin(), enclaves.end(),
            [](const EnclaveInfo& a, const EnclaveInfo& b) { return a.name < b.name; });
  return enclaves;
}

Expected<EnclaveFiles> enclave_files(const std::string& keystore, const std::string& enclave) {
  // Accept the ROS spelling "/dvrk" as well as "dvrk".
  const std::string name = !enclave.empty() && enclave.front() == '/' ? enclave.substr(1) : enclave;
  if (!valid_enclave_name(name)) return name_error(enclave);
  std::error_code ec;
  const fs::path base = fs::absolute(fs::path(enclave_dir(keystore, name)), ec).lexically_normal();
  if (ec || !fs::is_directory(base, ec))
    return Error{base.string() + ": no enclave '" + name + "' in keystore " + keystore};
  EnclaveFiles files{(base / "identity_ca.cert.pem").string(), (base / "cert.pem").string(),
                     (base / "key.pem").string(), (base / "permissions_ca.cert.pem").string(),
                     (base / "governance.p7s").string(), (base / "permissions.p7s").string()};
  for (const std::string* path : {&files.identity_ca, &files.cert, &files.key,
                                  &files.permissions_ca, &files.governance, &files.permissions}) {
    if (!fs::is_regular_file(*path, ec)) return Error{*path + ": missing (enclave incomplete)"};
    if (::access(path->c_str(), R_OK) != 0)
      return Error{*path + ": not readable (" + std::strerror(errno) + ")"};
  }
  struct stat st{};
  if (::stat(files.key.c_str(), &st) != 0 || (st.st_mode & 077) != 0)
    return Error{files.key + ": private key is group/world accessible; it must be mode 0600 "
                             "(chmod 600 " + files.key + ")"};
  return files;
}

}  // namespace lapsurgie::devices::security
