#pragma once
// What a secured participant needs from its enclave, and the start-up check that turns
// every way the material can be wrong into one line (Fast DDS itself would print a flood of
// log lines and refuse the participant without saying which file is at fault).
//
// check_enclave() verifies, in order, and throws ConfigError naming the file at the first
// problem:
//   1. every file of the enclave exists (keystore.hpp's layout);
//   2. the identity CA, certificate and key read as PEM, the key is the certificate's;
//   3. the certificate is signed by the identity CA and valid now (not before / expired);
//   4. governance.p7s and permissions.p7s verify against the permissions CA;
//   5. the permissions hold a grant for the certificate's subject, valid now.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace harc::security {

struct EnclaveFiles {
  std::string dir;
  std::string identity_ca;     ///< identity_ca.cert.pem
  std::string certificate;     ///< cert.pem
  std::string private_key;     ///< key.pem
  std::string permissions_ca;  ///< permissions_ca.cert.pem
  std::string governance;      ///< governance.p7s
  std::string permissions;     ///< permissions.p7s
};

/// The files of `enclave` in `keystore`. @throws ConfigError for a bad enclave name.
EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave);

/// @throws ConfigError (see above).
void check_enclave(const EnclaveFiles& files, std::chrono::system_clock::time_point now);

/// The participant properties that turn on the builtin plugins with these files
/// (dds.sec.auth.plugin = builtin.PKI-DH, dds.sec.access.plugin = builtin.Access-Permissions,
/// dds.sec.crypto.plugin = builtin.AES-GCM-GMAC, and their file:// URIs).
std::vector<std::pair<std::string, std::string>> security_properties(const EnclaveFiles& files);

}  // namespace harc::security
