#include <harc/base/error.hpp>
#include <harc/security/documents.hpp>

#include <gtest/gtest.h>

namespace harc::security {
namespace {

using std::chrono::hours;
using std::chrono::system_clock;

TEST(Documents, EnclaveNames) {
  for (const char* ok : {"/a", "/talker", "/friwalk/nuc", "/x_1/y2"}) {
    EXPECT_NO_THROW(check_enclave_name(ok)) << ok;
  }
  for (const char* bad : {"", "/", "a", "/a/", "//a", "/a//b", "/a b", "/a-b", "/../x"}) {
    EXPECT_THROW(check_enclave_name(bad), ConfigError) << bad;
  }
  EXPECT_THROW(check_enclave_name("/" + std::string(300, 'a')), ConfigError);
  EXPECT_EQ(enclave_subject("/walker"), "CN=/walker");
}

TEST(Documents, GovernanceEncryptsAndControlsAccess) {
  const std::string g = governance_xml();
  EXPECT_NE(g.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(g.find("<enable_join_access_control>true"), std::string::npos);
  EXPECT_NE(g.find("<discovery_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(g.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(g.find("<enable_write_access_control>true"), std::string::npos);
}

TEST(Documents, PermissionsRoundTrip) {
  const auto from = system_clock::from_time_t(1766379600);  // 2025-12-22T05:00:00Z
  const Validity v{from, from + hours(24)};
  const std::string xml =
      permissions_xml("CN=/walker", v, TopicGrant{{"rt/a", "rq/b<c>Request"}, {}});
  EXPECT_NE(xml.find("<not_before>2025-12-22T05:00:00</not_before>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("rq/b&lt;c&gt;Request"), std::string::npos);
  EXPECT_EQ(xml.find("<subscribe>"), std::string::npos);  // nothing to subscribe: no element
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  const auto grants = parse_grants(xml, "p.xml");
  ASSERT_EQ(grants.size(), 1u);
  EXPECT_EQ(grants[0].subject_name, "CN=/walker");
  EXPECT_EQ(grants[0].not_before, v.not_before);
  EXPECT_EQ(grants[0].not_after, v.not_after);
}

TEST(Documents, BadPermissionsDocumentsNameTheFile) {
  for (const char* bad : {"not xml <", "<dds/>", "<dds><permissions/></dds>",
                          "<dds><permissions><grant><subject_name>CN=/a</subject_name>"
                          "</grant></permissions></dds>"}) {
    try {
      parse_grants(bad, "perm.xml");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("perm.xml: ", 0), 0u) << e.what();
    }
  }
}

TEST(Documents, SubjectsCompareWithoutSpacing) {
  EXPECT_EQ(normalize_subject("CN = /a, O = harc"), "CN=/a,O=harc");
  EXPECT_EQ(normalize_subject("CN=/a"), "CN=/a");
}

}  // namespace
}  // namespace harc::security
