#pragma once
// A DDS-Security keystore laid out as SROS2's (`ros2 security create_keystore`), so that a
// ROS 2 user recognises it:
//
//   KS/public/ca.cert.pem               the CA (identity CA = permissions CA, as SROS2)
//   KS/public/{identity,permissions}_ca.cert.pem -> ca.cert.pem
//   KS/private/ca.key.pem               mode 0600 in a 0700 directory
//   KS/private/{identity,permissions}_ca.key.pem -> ca.key.pem
//   KS/enclaves/governance.xml, governance.p7s   (documents.hpp, signed by the CA)
//   KS/enclaves/<enclave>/{cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
//                          governance.p7s, permissions.xml, permissions.p7s}
//
// Departure from SROS2: an enclave holds copies of the CA certificate and the governance
// instead of symbolic links, so that the one directory copied onto a host (a BeagleBone
// gets only its own enclave) is complete. Keys: EC P-256; signatures ECDSA-SHA256; the
// documents are S/MIME signed as `openssl smime -sign -text` does.
#include <harc/security/documents.hpp>

#include <chrono>
#include <optional>
#include <string>

namespace harc::security {

struct CertificateOptions {
  /// Start of validity; default: now minus an hour (hosts' clocks differ a little).
  std::optional<TimePoint> not_before;
  std::chrono::hours lifetime{24 * 365 * 10};  ///< 10 years
};

/// Creates a keystore in `dir` (created; an existing one must be empty).
/// @throws ConfigError when `dir` is a keystore already or a non-empty directory, IoError
/// when a file cannot be written.
void create_keystore(const std::string& dir, const CertificateOptions& options = {});

/// Creates the enclave `enclave` ("/walker") in `keystore`: key, certificate with subject
/// CN=<enclave> signed by the identity CA, permissions for every topic
/// (TopicGrant::everything()) until a policy narrows them.
/// @throws ConfigError for a bad enclave name, an incomplete keystore, an existing enclave.
void create_enclave(const std::string& keystore, const std::string& enclave,
                    const CertificateOptions& options = {});

/// Replaces an enclave's permissions with `grant` (signed by the permissions CA), valid as
/// long as its certificate. @throws ConfigError when the enclave does not exist.
void write_permissions(const std::string& keystore, const std::string& enclave,
                       const TopicGrant& grant);

/// KS/enclaves/<enclave without its leading '/'>. @throws ConfigError for a bad name.
std::string enclave_dir(const std::string& keystore, const std::string& enclave);

}  // namespace harc::security
