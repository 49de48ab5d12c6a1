#include "pki.hpp"

#include <harc/base/error.hpp>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <cstdint>
#include <ctime>

namespace harc::security::internal {

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};

Bio memory_bio() { return Bio(BIO_new(BIO_s_mem())); }
Bio memory_bio(const std::string& s) {
  return Bio(BIO_new_mem_buf(s.data(), static_cast<int>(s.size())));
}

std::string contents(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

[[noreturn]] void fail(const std::string& what) {
  const std::string why = openssl_error();
  throw Error(what + (why.empty() ? "" : ": " + why));
}

std::string time_text(const ASN1_TIME* t) {
  Bio b = memory_bio();
  ASN1_TIME_print(b.get(), t);
  return contents(b.get());
}

}  // namespace

std::string openssl_error() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (out.empty()) out = buf;  // the first is the root cause
  }
  return out;
}

Key generate_key() {
  Key k(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
  if (!k) fail("cannot generate an EC P-256 key");
  return k;
}

Cert make_certificate(const std::string& subject_cn, EVP_PKEY* public_key, X509* issuer,
                      EVP_PKEY* issuer_key, std::chrono::system_clock::time_point not_before,
                      std::chrono::system_clock::time_point not_after, bool ca) {
  Cert c(X509_new());
  if (!c) fail("X509_new");
  X509_set_version(c.get(), 2);  // v3: extensions
  uint64_t serial = 0;
  if (RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial) != 1) fail("RAND_bytes");
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(c.get()), serial >> 1);  // positive
  ASN1_TIME_set(X509_getm_notBefore(c.get()), std::chrono::system_clock::to_time_t(not_before));
  ASN1_TIME_set(X509_getm_notAfter(c.get()), std::chrono::system_clock::to_time_t(not_after));
  X509_NAME* name = X509_get_subject_name(c.get());
  if (X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                                 reinterpret_cast<const unsigned char*>(subject_cn.c_str()), -1, -1,
                                 0) != 1) {
    fail("cannot set the subject CN=" + subject_cn);
  }
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(c.get(), public_key);
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer ? issuer : c.get(), c.get(), nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, NID_basic_constraints,
                                            ca ? "critical,CA:TRUE" : "CA:FALSE");
  if (ext == nullptr) fail("basicConstraints");
  X509_add_ext(c.get(), ext, -1);
  X509_EXTENSION_free(ext);
  if (X509_sign(c.get(), issuer_key, EVP_sha256()) <= 0) fail("cannot sign the certificate");
  return c;
}

std::string to_pem(X509* cert) {
  Bio b = memory_bio();
  if (PEM_write_bio_X509(b.get(), cert) != 1) fail("PEM_write_bio_X509");
  return contents(b.get());
}

std::string to_pem(EVP_PKEY* key) {
  Bio b = memory_bio();
  if (PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1)
    fail("PEM_write_bio_PrivateKey");
  return contents(b.get());
}

Cert read_certificate(const std::string& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  Cert c(b ? PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!c) {
    const std::string why = openssl_error();
    throw ConfigError(path + ": not a PEM certificate" + (why.empty() ? "" : " (" + why + ")"));
  }
  return c;
}

Key read_private_key(const std::string& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  Key k(b ? PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!k) {
    const std::string why = openssl_error();
    throw ConfigError(path + ": not a PEM private key" + (why.empty() ? "" : " (" + why + ")"));
  }
  return k;
}

std::string smime_sign(const std::string& document, X509* cert, EVP_PKEY* key) {
  constexpr int kFlags = PKCS7_TEXT | PKCS7_DETACHED;
  Bio in = memory_bio(document);
  std::unique_ptr<PKCS7, Pkcs7Free> p7(PKCS7_sign(cert, key, nullptr, in.get(), kFlags));
  if (!p7) fail("cannot sign the document");
  Bio again = memory_bio(document);  // the detached content is written out once more
  Bio out = memory_bio();
  if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), kFlags) != 1) fail("SMIME_write_PKCS7");
  return contents(out.get());
}

std::string smime_verify(const std::string& path, X509* trusted) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) throw ConfigError(path + ": cannot be read");
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    openssl_error();
    throw ConfigError(path + ": not an S/MIME signed document");
  }
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), trusted);
  Bio out = memory_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    const std::string why = openssl_error();
    throw ConfigError(path + ": signature does not verify against the permissions CA" +
                      (why.empty() ? "" : " (" + why + ")"));
  }
  return contents(out.get());
}

std::string subject_of(X509* cert) {
  Bio b = memory_bio();
  X509_NAME_print_ex(b.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return contents(b.get());
}

std::string not_after_text(X509* cert) { return time_text(X509_get0_notAfter(cert)); }
std::string not_before_text(X509* cert) { return time_text(X509_get0_notBefore(cert)); }

}  // namespace harc::security::internal
