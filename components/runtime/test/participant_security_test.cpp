// The participant builder with DDS-Security: Fast DDS accepts an enclave made by
// harc::security (its plugins on, the enclave in ROS 2's user data), and the ways the
// settings can be wrong are ConfigErrors before Fast DDS is asked.
#include <harc/base/check.hpp>
#include <harc/runtime/participant.hpp>
#include <harc/runtime/testing.hpp>
#include <harc/security/keystore.hpp>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace harc {
namespace {

namespace fdds = eprosima::fastdds::dds;

class SecuredParticipant : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("HARC_SECURITY_KEYSTORE");
    unsetenv("HARC_SECURITY_ENCLAVE");
    ks_ = (std::filesystem::temp_directory_path() /
           ("harc_participant_security_" + std::to_string(getpid())))
              .string();
    std::filesystem::remove_all(ks_);
    security::create_keystore(ks_);
    security::create_enclave(ks_, "/unit");
  }
  void TearDown() override { std::filesystem::remove_all(ks_); }
  ParticipantOptions options(const std::string& enclave) const {
    ParticipantOptions o;
    o.domain_id = testing::unique_domain_id();
    o.name = "participant_security_test";
    o.security = {ks_, enclave};
    return o;
  }
  std::string ks_;
};

TEST_F(SecuredParticipant, FastDdsAcceptsTheEnclaveWithItsPluginsOn) {
  fdds::DomainParticipant* p = create_participant(options("/unit"));
  ASSERT_NE(p, nullptr);
  const auto q = p->get_qos();
  const auto& props = q.properties().properties();
  auto value = [&](const std::string& name) {
    for (const auto& prop : props)
      if (prop.name() == name) return prop.value();
    return std::string();
  };
  EXPECT_EQ(value("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(value("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(value("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  const auto& ud = q.user_data().data_vec();
  EXPECT_EQ(std::string(ud.begin(), ud.end()), "enclave=/unit;");
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

TEST_F(SecuredParticipant, WrongSettingsAreConfigErrors) {
  EXPECT_THROW(create_participant(options("/absent")), ConfigError);
  EXPECT_THROW(create_participant(options("no_slash")), ConfigError);
  ParticipantOptions half = options("");
  EXPECT_THROW(create_participant(half), ConfigError);  // a keystore without an enclave
  setenv("HARC_SECURITY_ENCLAVE", "/unit", 1);
  EXPECT_THROW(resolve_security({}), ConfigError);  // enclave from the environment alone
  setenv("HARC_SECURITY_KEYSTORE", ks_.c_str(), 1);
  EXPECT_EQ(resolve_security({}).keystore, ks_);
  unsetenv("HARC_SECURITY_KEYSTORE");
  unsetenv("HARC_SECURITY_ENCLAVE");
}

}  // namespace
}  // namespace harc
