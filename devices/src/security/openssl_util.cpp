#include "security/openssl_util.hpp"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

namespace lapsurgie::devices::security::detail {
namespace {

struct BioFree { void operator()(BIO* p) const { BIO_free(p); } };
struct Pkcs7Free { void operator()(PKCS7* p) const { PKCS7_free(p); } };
struct StoreFree { void operator()(X509_STORE* p) const { X509_STORE_free(p); } };
struct StoreCtxFree { void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); } };
struct BnFree { void operator()(BIGNUM* p) const { BN_free(p); } };
struct ExtFree { void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); } };
using Bio = std::unique_ptr<BIO, BioFree>;
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;

constexpr long seconds_per_day = 86400;
constexpr int validity_days = 3650;

Error ssl_error(const std::string& what) { return Error{what + ": " + openssl_errors()}; }

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long length = BIO_get_mem_data(bio, &data);
  return length > 0 ? std::string(data, static_cast<std::size_t>(length)) : std::string();
}

Bio memory_bio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

bool add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  std::unique_ptr<X509_EXTENSION, ExtFree> ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  return ext && X509_add_ext(cert, ext.get(), -1) == 1;
}

Expected<Store> store_of(X509* ca) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) return ssl_error("certificate store");
  return store;
}

}  // namespace

std::string openssl_errors() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    if (!text.empty()) text += "; ";
    text += buffer;
  }
  return text.empty() ? "no OpenSSL error recorded" : text;
}

Expected<Key> generate_key() {
  Key key(EVP_EC_gen("prime256v1"));
  if (!key) return ssl_error("EC prime256v1 key generation");
  return key;
}

Expected<Cert> make_certificate(EVP_PKEY* key, const std::string& common_name, bool ca,
                                X509* issuer, EVP_PKEY* issuer_key) {
  Cert cert(X509_new());
  if (!cert || X509_set_version(cert.get(), 2) != 1) return ssl_error("X509_new");
  // Random positive serial of 159 bits (RFC 5280: at most 20 octets).
  unsigned char bytes[20];
  if (RAND_bytes(bytes, sizeof bytes) != 1) return ssl_error("RAND_bytes");
  bytes[0] &= 0x7f;
  bytes[0] |= 0x01;  // never zero, always 20 octets
  std::unique_ptr<BIGNUM, BnFree> serial(BN_bin2bn(bytes, sizeof bytes, nullptr));
  if (!serial || !BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())))
    return ssl_error("serial number");
  // A day early, as SROS2 does (clock skew; Connext reads it from the grant).
  if (!X509_gmtime_adj(X509_getm_notBefore(cert.get()), -seconds_per_day) ||
      !X509_time_adj_ex(X509_getm_notAfter(cert.get()), validity_days, 0, nullptr))
    return ssl_error("validity");
  X509_NAME* name = X509_get_subject_name(cert.get());
  if (X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                                 reinterpret_cast<const unsigned char*>(common_name.c_str()), -1,
                                 -1, 0) != 1)
    return ssl_error("subject " + common_name);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (X509_set_issuer_name(cert.get(), X509_get_subject_name(signer)) != 1 ||
      X509_set_pubkey(cert.get(), key) != 1)
    return ssl_error("issuer/public key");
  if (!add_extension(cert.get(), signer, NID_basic_constraints,
                     ca ? "critical,CA:TRUE,pathlen:1" : "CA:FALSE"))
    return ssl_error("basicConstraints");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) <= 0)
    return ssl_error("signing the certificate " + common_name);
  return cert;
}

std::string to_pem(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(bio.get(), cert);
  return bio_text(bio.get());
}

std::string to_pem(EVP_PKEY* key) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return bio_text(bio.get());
}

Expected<Cert> read_certificate(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  Bio bio = memory_bio(*text);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return ssl_error(path + ": not a PEM certificate");
  return cert;
}

Expected<Key> read_key(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  Bio bio = memory_bio(*text);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) return ssl_error(path + ": not an unencrypted PEM private key");
  return key;
}

std::string subject_rfc2253(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0,
                     XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return bio_text(bio.get());
}

std::string serial_hex(X509* cert) {
  std::unique_ptr<BIGNUM, BnFree> bn(ASN1_INTEGER_to_BN(X509_get_serialNumber(cert), nullptr));
  if (!bn) return "?";
  char* hex = BN_bn2hex(bn.get());
  std::string text = hex != nullptr ? hex : "?";
  OPENSSL_free(hex);
  return text;
}

std::string iso_time(const ASN1_TIME* time, bool zone) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return "?";
  char buffer[32];
  std::strftime(buffer, sizeof buffer, zone ? "%Y-%m-%dT%H:%M:%SZ" : "%Y-%m-%dT%H:%M:%S", &tm);
  return buffer;
}

Expected<bool> verify_chain(X509* cert, X509* ca) {
  auto store = store_of(ca);
  if (!store) return store.error();
  std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store->get(), cert, nullptr) != 1)
    return ssl_error("X509_STORE_CTX_init");
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
  if (X509_verify_cert(ctx.get()) != 1) {
    ERR_clear_error();
    return Error{std::string("certificate chain: ") +
                 X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get()))};
  }
  return true;
}

Expected<std::string> smime_sign(const std::string& document, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  Bio in = memory_bio(document);
  Pkcs7 p7(PKCS7_sign(nullptr, nullptr, nullptr, in.get(), flags | PKCS7_PARTIAL));
  if (!p7 || PKCS7_sign_add_signer(p7.get(), cert, key, EVP_sha256(), flags) == nullptr ||
      PKCS7_final(p7.get(), in.get(), flags) != 1)
    return ssl_error("S/MIME signature");
  Bio content = memory_bio(document);
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), content.get(), flags) != 1)
    return ssl_error("SMIME_write_PKCS7");
  return bio_text(out.get());
}

Expected<std::string> smime_verify(const std::string& smime, X509* ca) {
  auto store = store_of(ca);
  if (!store) return store.error();
  Bio in = memory_bio(smime);
  BIO* indata_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &indata_raw));
  Bio indata(indata_raw);
  if (!p7) return ssl_error("not an S/MIME document");
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store->get(), indata.get(), out.get(), PKCS7_TEXT) != 1)
    return ssl_error("signature does not verify against the permissions CA");
  return bio_text(out.get());
}

Expected<std::string> read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Error{path + ": cannot read (" + std::strerror(errno) + ")"};
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

Expected<bool> write_new_file(const std::string& path, const std::string& content, unsigned mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
                        static_cast<mode_t>(mode));
  if (fd < 0) return Error{path + ": cannot create (" + std::strerror(errno) + ")"};
  bool ok = ::fchmod(fd, static_cast<mode_t>(mode)) == 0;
  std::size_t written = 0;
  while (ok && written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) written += static_cast<std::size_t>(n);
  }
  const int saved = errno;
  ok = (::close(fd) == 0) && ok;
  if (!ok) return Error{path + ": cannot write (" + std::strerror(saved) + ")"};
  return true;
}

Expected<bool> make_directory(const std::string& path, unsigned mode) {
  if (::mkdir(path.c_str(), static_cast<mode_t>(mode)) == 0) {
    if (::chmod(path.c_str(), static_cast<mode_t>(mode)) != 0)
      return Error{path + ": cannot set mode (" + std::strerror(errno) + ")"};
    return true;
  }
  struct stat st{};
  if (errno == EEXIST && ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return true;
  return Error{path + ": cannot create directory (" + std::strerror(errno) + ")"};
}

}  // namespace lapsurgie::devices::security::detail
