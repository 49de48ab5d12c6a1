#include <harc/security/enclave.hpp>

#include <harc/base/error.hpp>
#include <harc/security/documents.hpp>
#include <harc/security/keystore.hpp>

#include "pki.hpp"

#include <openssl/x509.h>

#include <filesystem>

namespace harc::security {

namespace fs = std::filesystem;
using namespace internal;

EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave) {
  EnclaveFiles f;
  f.dir = enclave_dir(keystore, enclave);
  f.identity_ca = f.dir + "/identity_ca.cert.pem";
  f.certificate = f.dir + "/cert.pem";
  f.private_key = f.dir + "/key.pem";
  f.permissions_ca = f.dir + "/permissions_ca.cert.pem";
  f.governance = f.dir + "/governance.p7s";
  f.permissions = f.dir + "/permissions.p7s";
  return f;
}

void check_enclave(const EnclaveFiles& f, std::chrono::system_clock::time_point now) {
  std::error_code ec;
  if (!fs::is_directory(f.dir, ec)) {
    throw ConfigError("enclave directory " + f.dir + " does not exist");
  }
  for (const auto* path : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca,
                           &f.governance, &f.permissions}) {
    if (!fs::is_regular_file(*path, ec)) {
      throw ConfigError("incomplete enclave: " + *path + " is missing");
    }
  }
  const Cert identity_ca = read_certificate(f.identity_ca);
  const Cert cert = read_certificate(f.certificate);
  const Key key = read_private_key(f.private_key);
  const Cert permissions_ca = read_certificate(f.permissions_ca);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    openssl_error();
    throw ConfigError(f.private_key + ": not the key of " + f.certificate);
  }
  if (X509_verify(cert.get(), X509_get0_pubkey(identity_ca.get())) != 1) {
    openssl_error();
    throw ConfigError(f.certificate + ": not signed by the identity CA " + f.identity_ca);
  }
  std::time_t t = std::chrono::system_clock::to_time_t(now);
  if (X509_cmp_time(X509_get0_notAfter(cert.get()), &t) < 0) {
    throw ConfigError(f.certificate + ": certificate of " + subject_of(cert.get()) +
                      " expired on " + not_after_text(cert.get()));
  }
  if (X509_cmp_time(X509_get0_notBefore(cert.get()), &t) > 0) {
    throw ConfigError(f.certificate + ": certificate of " + subject_of(cert.get()) +
                      " is not valid before " + not_before_text(cert.get()));
  }
  smime_verify(f.governance, permissions_ca.get());
  const std::string permissions = smime_verify(f.permissions, permissions_ca.get());
  const std::string subject = normalize_subject(subject_of(cert.get()));
  bool subject_found = false;
  for (const auto& g : parse_grants(permissions, f.permissions)) {
    if (normalize_subject(g.subject_name) != subject) continue;
    subject_found = true;
    if (now >= g.not_before && now <= g.not_after) return;
  }
  throw ConfigError(
      f.permissions +
      (subject_found ? ": the grant for " + subject + " is not valid now"
                     : ": no grant for " + subject + " (the subject of " + f.certificate + ")"));
}

std::vector<std::pair<std::string, std::string>> security_properties(const EnclaveFiles& f) {
  auto uri = [](const std::string& path) {
    return "file://" + fs::absolute(path).lexically_normal().string();
  };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace harc::security
