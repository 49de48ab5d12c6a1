#include "harc/launch/systemd_unit.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace harc::launch {
namespace {

using ::testing::HasSubstr;

TEST(SystemdUnit, RunsTheHostsLaunchWithItsStopTimeout) {
  const auto d = parse_deployment(R"(name: friwalk
hosts: {nuc: {address: 10.1.0.1}, bbb: {address: 10.1.0.2}, spare: {address: 10.1.0.3}}
processes:
  - {name: can, host: bbb, components: [can_bridge], stop_timeout_s: 7.5}
  - {name: walker, host: nuc, components: [walker_arbitration]}
)",
                                  "deploy/friwalk.yaml");
  SystemdUnitOptions o{"/usr/bin/harc", "/opt/harc/deploy/friwalk.yaml", "/opt/harc", "harc",
                       UnitKind::kLaunch};
  EXPECT_EQ(systemd_unit_name(d, "bbb", UnitKind::kLaunch), "harc-friwalk-bbb.service");
  const std::string unit = systemd_unit(d, "bbb", o);
  EXPECT_THAT(unit, HasSubstr("ExecStart=\"/usr/bin/harc\" launch "
                              "\"/opt/harc/deploy/friwalk.yaml\" --host \"bbb\"\n"));
  EXPECT_THAT(unit, HasSubstr("Description=harc friwalk on bbb (can)\n"));
  EXPECT_THAT(unit, HasSubstr("TimeoutStopSec=13\n"));
  EXPECT_THAT(unit, HasSubstr("KillSignal=SIGINT\n"));
  EXPECT_THAT(unit, HasSubstr("User=harc\n"));
  EXPECT_THAT(unit, HasSubstr("LimitRTPRIO=99\n"));  // the bridge's HARC_REALTIME_PRIORITY
  EXPECT_THAT(unit, HasSubstr("WorkingDirectory=/opt/harc\n"));
  EXPECT_THROW(systemd_unit(d, "nope", o), DeploymentError);
  EXPECT_THROW(systemd_unit(d, "spare", o), DeploymentError);  // runs nothing
}

TEST(SystemdUnit, QuotesPathsForSystemd) {
  const auto d = parse_deployment(
      "hosts: {h: {address: 10.0.0.1}}\n"
      "processes: [{name: p, components: [x]}]\n",
      "/tmp/a.yaml");
  const std::string unit = systemd_unit(
      d, "h", {"/opt/my harc/harc", "/tmp/100%\"q\".yaml", "/tmp", "", UnitKind::kLaunch});
  EXPECT_THAT(unit,
              HasSubstr("ExecStart=\"/opt/my harc/harc\" launch \"/tmp/100%%\\\"q\\\".yaml\""));
  EXPECT_EQ(unit.find("User="), std::string::npos);
}

TEST(SystemdUnit, AgentUnitRunsTheSecuredAgentOnTheDeploymentsDomain) {
  const auto d = parse_deployment(R"(name: friwalk
domain_id: 21
security: {keystore: keystore}
hosts: {bbb: {address: 10.1.0.2}}
processes: [{name: can, components: [can_bridge]}]
)",
                                  "deploy/friwalk.yaml");
  SystemdUnitOptions o{"/usr/bin/harc", "/opt/harc/deploy/friwalk.yaml", "/opt/harc", ""};
  EXPECT_EQ(systemd_unit_name(d, "bbb"), "harc-agent-bbb.service");
  const std::string unit = systemd_unit(d, "bbb", o);
  EXPECT_THAT(unit, HasSubstr("ExecStart=\"/usr/bin/harc\" agent --host \"bbb\"\n"));
  EXPECT_THAT(unit, HasSubstr("Environment=HARC_DOMAIN_ID=21\n"));
  EXPECT_THAT(unit,
              HasSubstr("Environment=\"HARC_SECURITY_KEYSTORE=/opt/harc/deploy/keystore\"\n"));
  EXPECT_THAT(unit, HasSubstr("Environment=HARC_SECURITY_ENCLAVE=/harc/agents\n"));
}

}  // namespace
}  // namespace harc::launch
