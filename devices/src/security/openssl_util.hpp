#pragma once
// OpenSSL helpers of the keystore: owned handles, EC keys, X.509
// certificates, S/MIME signatures, and the file writes with their modes.

#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <memory>
#include <string>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::devices::security::detail {

struct KeyFree { void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); } };
struct CertFree { void operator()(X509* p) const { X509_free(p); } };
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, CertFree>;

/// The latest OpenSSL error queue as text (and clears it).
std::string openssl_errors();

/// A new EC prime256v1 key.
Expected<Key> generate_key();

/// A certificate for `key` with subject CN=`common_name`, a random 159-bit
/// serial, valid from a day ago for 10 years, ECDSA-SHA256 signed by
/// `issuer_key` (`issuer` null: self-signed). `ca`: basicConstraints
/// critical CA:TRUE, pathlen:1 (SROS2's CAs); otherwise CA:FALSE.
Expected<Cert> make_certificate(EVP_PKEY* key, const std::string& common_name, bool ca,
                                X509* issuer, EVP_PKEY* issuer_key);

std::string to_pem(X509* cert);
std::string to_pem(EVP_PKEY* key);  ///< PKCS#8, unencrypted
Expected<Cert> read_certificate(const std::string& path);
Expected<Key> read_key(const std::string& path);

std::string subject_rfc2253(X509* cert);  ///< as Fast DDS prints it: "CN=/dvrk"
std::string serial_hex(X509* cert);
std::string iso_time(const ASN1_TIME* time, bool zone);  ///< "2035-05-01T12:00:00" (+ "Z")

/// X509_verify_cert of `cert` against `ca` alone, with Fast DDS's flags.
Expected<bool> verify_chain(X509* cert, X509* ca);

/// `openssl smime -sign -text`: detached S/MIME, text/plain, SHA-256, by `cert`/`key`.
Expected<std::string> smime_sign(const std::string& document, X509* cert, EVP_PKEY* key);
/// Fast DDS's check: PKCS7_verify against `ca` with PKCS7_TEXT; the signed text.
Expected<std::string> smime_verify(const std::string& smime, X509* ca);

Expected<std::string> read_file(const std::string& path);
/// Writes a new file; fails if it exists. `mode` is applied exactly (fchmod).
Expected<bool> write_new_file(const std::string& path, const std::string& content, unsigned mode);
/// Creates `path` with `mode` (exactly), or checks an existing one is a directory.
Expected<bool> make_directory(const std::string& path, unsigned mode);

}  // namespace lapsurgie::devices::security::detail
