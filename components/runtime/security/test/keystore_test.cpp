// The keystore as create_keystore/create_enclave write it passes the start-up check, and
// each way the material can be wrong fails it with a line naming the file and the reason.
#include <harc/base/error.hpp>
#include <harc/security/enclave.hpp>
#include <harc/security/keystore.hpp>

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace harc::security {
namespace {

namespace fs = std::filesystem;
using std::chrono::hours;
using std::chrono::system_clock;

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("harc_keystore_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    ks_ = (root_ / "ks").string();
    create_keystore(ks_);
  }
  void TearDown() override { fs::remove_all(root_); }

  /// The message check_enclave throws for `enclave`, or "" when it passes.
  std::string check(const std::string& enclave,
                    system_clock::time_point now = system_clock::now()) {
    try {
      check_enclave(enclave_files(ks_, enclave), now);
      return "";
    } catch (const ConfigError& e) {
      return e.what();
    }
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path root_;
  std::string ks_;
};

TEST_F(KeystoreTest, LayoutIsSros2s) {
  for (const char* f :
       {"public/ca.cert.pem", "public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
        "private/ca.key.pem", "enclaves/governance.xml", "enclaves/governance.p7s"}) {
    EXPECT_TRUE(fs::exists(fs::path(ks_) / f)) << f;
  }
  create_enclave(ks_, "/friwalk/nuc");
  const fs::path e = fs::path(ks_) / "enclaves" / "friwalk" / "nuc";
  for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem",
                        "governance.p7s", "permissions.xml", "permissions.p7s"}) {
    EXPECT_TRUE(fs::is_regular_file(e / f)) << f;
  }
  struct stat st {};
  ASSERT_EQ(::stat((e / "key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(::stat((fs::path(ks_) / "private").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  // S/MIME as `openssl smime -sign -text` writes it (what Fast DDS reads).
  EXPECT_NE(read(e / "permissions.p7s").find("multipart/signed"), std::string::npos);
  EXPECT_NE(read(e / "permissions.xml").find("<topic>*</topic>"), std::string::npos);
}

TEST_F(KeystoreTest, FreshEnclavePassesTheCheck) {
  create_enclave(ks_, "/talker");
  EXPECT_EQ(check("/talker"), "");
  const auto props = security_properties(enclave_files(ks_, "/talker"));
  ASSERT_EQ(props.size(), 9u);
  EXPECT_EQ(props[0].second, "builtin.PKI-DH");
  EXPECT_EQ(props[1].second.rfind("file:///", 0), 0u) << props[1].second;
}

TEST_F(KeystoreTest, RefusesExistingKeystoreAndEnclave) {
  EXPECT_THROW(create_keystore(ks_), ConfigError);
  create_enclave(ks_, "/a");
  EXPECT_THROW(create_enclave(ks_, "/a"), ConfigError);
  EXPECT_THROW(create_enclave(ks_, "a"), ConfigError);
  EXPECT_THROW(create_enclave((root_ / "nothing").string(), "/a"), ConfigError);
}

TEST_F(KeystoreTest, MissingFileIsNamed) {
  create_enclave(ks_, "/a");
  fs::remove(fs::path(ks_) / "enclaves" / "a" / "key.pem");
  EXPECT_NE(check("/a").find("key.pem is missing"), std::string::npos) << check("/a");
  EXPECT_NE(check("/nope").find("does not exist"), std::string::npos) << check("/nope");
}

TEST_F(KeystoreTest, ExpiredAndNotYetValidCertificates) {
  CertificateOptions old;
  old.not_before = system_clock::now() - hours(48);
  old.lifetime = hours(24);
  create_enclave(ks_, "/old", old);
  EXPECT_NE(check("/old").find("expired on"), std::string::npos) << check("/old");
  create_enclave(ks_, "/new");
  EXPECT_NE(check("/new", system_clock::now() - hours(24 * 2)).find("not valid before"),
            std::string::npos);
}

TEST_F(KeystoreTest, CertificateOfAnotherCaIsRefused) {
  const std::string other = (root_ / "other").string();
  create_keystore(other);
  create_enclave(other, "/a");
  create_enclave(ks_, "/a");
  const fs::path mine = fs::path(ks_) / "enclaves" / "a";
  const fs::path theirs = fs::path(other) / "enclaves" / "a";
  fs::copy_file(theirs / "cert.pem", mine / "cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(theirs / "key.pem", mine / "key.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(check("/a").find("not signed by the identity CA"), std::string::npos) << check("/a");
}

TEST_F(KeystoreTest, WronglySignedOrTamperedPermissionsAreRefused) {
  const std::string other = (root_ / "other").string();
  create_keystore(other);
  create_enclave(other, "/a");
  create_enclave(ks_, "/a");
  const fs::path mine = fs::path(ks_) / "enclaves" / "a";
  fs::copy_file(fs::path(other) / "enclaves" / "a" / "permissions.p7s", mine / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(check("/a").find("permissions.p7s: signature does not verify"), std::string::npos)
      << check("/a");
  // Same CA, but the text changed after signing (a grant widened by hand).
  write_permissions(ks_, "/a", TopicGrant{{"rt/x"}, {}});
  std::string p7 = read(mine / "permissions.p7s");
  const auto at = p7.find("rt/x");
  ASSERT_NE(at, std::string::npos);
  p7.replace(at, 4, "rt/*");
  std::ofstream(mine / "permissions.p7s") << p7;
  EXPECT_NE(check("/a").find("signature does not verify"), std::string::npos) << check("/a");
}

TEST_F(KeystoreTest, PermissionsOfAnotherEnclaveDoNotMatch) {
  create_enclave(ks_, "/a");
  create_enclave(ks_, "/b");
  const fs::path e = fs::path(ks_) / "enclaves";
  fs::copy_file(e / "b" / "permissions.p7s", e / "a" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(check("/a").find("no grant for CN=/a"), std::string::npos) << check("/a");
}

TEST_F(KeystoreTest, WritePermissionsNarrowsTheGrant) {
  create_enclave(ks_, "/walker");
  write_permissions(ks_, "/walker",
                    TopicGrant{{"rt/walker/wheels/torque_cmd"}, {"rt/walker/wheels/state"}});
  EXPECT_EQ(check("/walker"), "");
  const std::string xml = read(fs::path(ks_) / "enclaves" / "walker" / "permissions.xml");
  EXPECT_EQ(xml.find("<topic>*</topic>"), std::string::npos);
  EXPECT_NE(xml.find("<publish>\n          <topics>\n            <topic>rt/walker/wheels/"
                     "torque_cmd</topic>"),
            std::string::npos)
      << xml;
  EXPECT_THROW(write_permissions(ks_, "/absent", TopicGrant::everything()), ConfigError);
}

}  // namespace
}  // namespace harc::security
