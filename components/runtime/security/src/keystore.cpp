#include <harc/security/keystore.hpp>

#include <harc/base/error.hpp>

#include "pki.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace harc::security {

namespace fs = std::filesystem;
using namespace internal;

namespace {

constexpr const char* kCaCn = "harc keystore CA";

/// Writes `text` to `path` (replacing it) with `mode`, through a fresh file so that a key
/// is never readable by others, not even for a moment.
void write_file(const fs::path& path, const std::string& text, mode_t mode) {
  const fs::path tmp = path.string() + ".tmp";
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0) throw IoError("cannot create " + tmp.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw IoError("cannot write " + tmp.string() + ": " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, mode) != 0 || ::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    throw IoError("cannot write " + path.string() + ": " + std::strerror(errno));
  }
}

void make_dir(const fs::path& dir, fs::perms perms) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir.string() + ": " + ec.message());
  fs::permissions(dir, perms, ec);
  if (ec) throw IoError("cannot set the mode of " + dir.string() + ": " + ec.message());
}

void link(const fs::path& target, const fs::path& name) {
  std::error_code ec;
  fs::remove(name, ec);
  fs::create_symlink(target, name, ec);
  if (ec) throw IoError("cannot link " + name.string() + ": " + ec.message());
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot be read");
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct Ca {
  Cert cert;
  Key key;
};

/// The keystore's CA, after checking the keystore is complete.
Ca load_ca(const std::string& keystore) {
  const fs::path ks(keystore);
  for (const auto& f : {ks / "public" / "ca.cert.pem", ks / "private" / "ca.key.pem",
                        ks / "enclaves" / "governance.p7s"}) {
    std::error_code ec;
    if (!fs::is_regular_file(f, ec)) {
      throw ConfigError("keystore " + keystore + " is incomplete: " + f.string() + " is missing");
    }
  }
  return {read_certificate((ks / "public" / "ca.cert.pem").string()),
          read_private_key((ks / "private" / "ca.key.pem").string())};
}

Validity validity_of(const CertificateOptions& o) {
  const TimePoint from =
      o.not_before.value_or(std::chrono::system_clock::now() - std::chrono::hours(1));
  return {from, from + o.lifetime};
}

}  // namespace

std::string enclave_dir(const std::string& keystore, const std::string& enclave) {
  check_enclave_name(enclave);
  return (fs::path(keystore) / "enclaves" / enclave.substr(1)).string();
}

void create_keystore(const std::string& dir, const CertificateOptions& options) {
  const fs::path ks(dir);
  std::error_code ec;
  if (fs::exists(ks / "enclaves" / "governance.p7s", ec)) {
    throw ConfigError(dir + " is a keystore already");
  }
  if (fs::exists(ks, ec) && (!fs::is_directory(ks, ec) || !fs::is_empty(ks, ec))) {
    throw ConfigError(dir + ": exists and is not an empty directory");
  }
  make_dir(ks, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                   fs::perms::others_read | fs::perms::others_exec);
  make_dir(ks / "public", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  make_dir(ks / "private", fs::perms::owner_all);
  make_dir(ks / "enclaves", fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                fs::perms::others_read | fs::perms::others_exec);
  const Validity v = validity_of(options);
  const Key key = generate_key();
  const Cert cert = make_certificate(kCaCn, key.get(), nullptr, key.get(), v.not_before,
                                     v.not_after, /*ca=*/true);
  write_file(ks / "private" / "ca.key.pem", to_pem(key.get()), 0600);
  write_file(ks / "public" / "ca.cert.pem", to_pem(cert.get()), 0644);
  for (const char* role : {"identity_ca", "permissions_ca"}) {
    link("ca.cert.pem", ks / "public" / (std::string(role) + ".cert.pem"));
    link("ca.key.pem", ks / "private" / (std::string(role) + ".key.pem"));
  }
  const std::string governance = governance_xml();
  write_file(ks / "enclaves" / "governance.xml", governance, 0644);
  write_file(ks / "enclaves" / "governance.p7s", smime_sign(governance, cert.get(), key.get()),
             0644);
}

void create_enclave(const std::string& keystore, const std::string& enclave,
                    const CertificateOptions& options) {
  const fs::path dir = enclave_dir(keystore, enclave);
  const Ca ca = load_ca(keystore);
  std::error_code ec;
  if (fs::exists(dir / "cert.pem", ec)) {
    throw ConfigError("enclave " + enclave + " exists already in " + keystore);
  }
  make_dir(dir, fs::perms::owner_all);
  const Validity v = validity_of(options);
  const Key key = generate_key();
  const Cert cert = make_certificate(enclave, key.get(), ca.cert.get(), ca.key.get(), v.not_before,
                                     v.not_after, /*ca=*/false);
  const fs::path ks(keystore);
  const std::string ca_pem = to_pem(ca.cert.get());
  write_file(dir / "key.pem", to_pem(key.get()), 0600);
  write_file(dir / "cert.pem", to_pem(cert.get()), 0644);
  write_file(dir / "identity_ca.cert.pem", ca_pem, 0644);
  write_file(dir / "permissions_ca.cert.pem", ca_pem, 0644);
  write_file(dir / "governance.p7s", read_text(ks / "enclaves" / "governance.p7s"), 0644);
  const std::string permissions =
      permissions_xml(enclave_subject(enclave), v, TopicGrant::everything());
  write_file(dir / "permissions.xml", permissions, 0644);
  write_file(dir / "permissions.p7s", smime_sign(permissions, ca.cert.get(), ca.key.get()), 0644);
}

void write_permissions(const std::string& keystore, const std::string& enclave,
                       const TopicGrant& grant) {
  const fs::path dir = enclave_dir(keystore, enclave);
  const Ca ca = load_ca(keystore);
  std::error_code ec;
  if (!fs::exists(dir / "cert.pem", ec)) {
    throw ConfigError("no enclave " + enclave + " in " + keystore +
                      " (harc security create-enclave " + keystore + " " + enclave + ")");
  }
  const Cert cert = read_certificate((dir / "cert.pem").string());
  auto to_time_point = [](const ASN1_TIME* t) {
    std::tm tm{};
    ASN1_TIME_to_tm(t, &tm);
    return std::chrono::system_clock::from_time_t(timegm(&tm));
  };
  const Validity v{to_time_point(X509_get0_notBefore(cert.get())),
                   to_time_point(X509_get0_notAfter(cert.get()))};
  const std::string permissions = permissions_xml(enclave_subject(enclave), v, grant);
  write_file(dir / "permissions.xml", permissions, 0644);
  write_file(dir / "permissions.p7s", smime_sign(permissions, ca.cert.get(), ca.key.get()), 0644);
}

}  // namespace harc::security
