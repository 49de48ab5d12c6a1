#pragma once
// Thin RAII over the libcrypto calls the keystore and the enclave check share: EC P-256
// keys, X.509 certificates signed with ECDSA-SHA256 (the identity and permissions CA
// algorithm Fast DDS's PKI-DH and Access-Permissions plugins accept), S/MIME signing and
// verification in the form `openssl smime -sign -text` writes and Fast DDS reads
// (SMIME_read_PKCS7 + PKCS7_verify with PKCS7_TEXT). Internal to harc::security.
#include <openssl/evp.h>
#include <openssl/x509.h>

#include <chrono>
#include <memory>
#include <string>

namespace harc::security::internal {

struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CertFree {
  void operator()(X509* c) const { X509_free(c); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, CertFree>;

/// The queued OpenSSL error text (empty when none), clearing the queue.
std::string openssl_error();

Key generate_key();
/// A certificate for `subject_cn`, valid [not_before, not_after], signed by `issuer_key`
/// (issuer: `issuer`, or itself when null). `ca` sets basicConstraints CA:TRUE.
Cert make_certificate(const std::string& subject_cn, EVP_PKEY* public_key, X509* issuer,
                      EVP_PKEY* issuer_key, std::chrono::system_clock::time_point not_before,
                      std::chrono::system_clock::time_point not_after, bool ca);

std::string to_pem(X509* cert);
std::string to_pem(EVP_PKEY* key);
/// Reads a PEM file; @throws ConfigError naming `path` and OpenSSL's reason.
Cert read_certificate(const std::string& path);
Key read_private_key(const std::string& path);

/// `document` signed by (cert, key): S/MIME multipart/signed, content as text/plain.
std::string smime_sign(const std::string& document, X509* cert, EVP_PKEY* key);
/// The signed content of the S/MIME file `path` if its signature verifies against
/// `trusted` (the permissions CA); @throws ConfigError naming `path` otherwise.
std::string smime_verify(const std::string& path, X509* trusted);

/// "CN=/walker" (RFC 2253).
std::string subject_of(X509* cert);
/// "Dec 22 05:00:00 2036 GMT".
std::string not_after_text(X509* cert);
std::string not_before_text(X509* cert);

}  // namespace harc::security::internal
