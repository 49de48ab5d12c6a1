#include "harc/launch/launch_plan.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace harc::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kFile = R"(name: t
domain_id: 9
discovery: {mode: server, host: nuc, port: 11900}
hosts:
  nuc: {address: 10.1.0.1}
  bbb: {address: 10.1.0.2}
processes:
  - name: walker
    host: nuc
    components: [walker_arbitration, semantic_prior]
    parameters: [p.yaml]
    args: [-p, "x.y:=1"]
    env: {HARC_DOMAIN_ID: "overridden"}
    depends_on: [tool]
  - name: tool
    host: nuc
    command: [harc, topic, list]
  - name: can
    host: bbb
    components: [can_bridge]
    respawn: always
)";

TEST(LaunchPlan, ServerFirstThenDependencyOrderWithHarcRunCommandLines) {
  const auto d = parse_deployment(kFile, "deploy/t.yaml");
  const auto plan = launch_plan(d, "nuc", "/run/t-nuc.xml", "/usr/bin/harc");
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[0].name, "discovery_server");
  EXPECT_THAT(plan[0].argv,
              ElementsAre("fast-discovery-server", "-i", "0", "-l", "10.1.0.1", "-p", "11900"));
  EXPECT_EQ(plan[1].name, "tool");
  EXPECT_THAT(plan[1].argv, ElementsAre("harc", "topic", "list"));
  EXPECT_EQ(plan[1].env.at("FASTRTPS_DEFAULT_PROFILES_FILE"), "/run/t-nuc.xml");
  EXPECT_EQ(plan[1].env.at("HARC_HOST"), "nuc");
  EXPECT_EQ(plan[2].name, "walker");
  EXPECT_THAT(plan[2].argv,
              ElementsAre("/usr/bin/harc", "run", "walker_arbitration", "semantic_prior",
                          "--process", "walker", "--profile", "/run/t-nuc.xml", "--domain", "9",
                          "--params", "deploy/p.yaml", "-p", "x.y:=1"));
  EXPECT_EQ(plan[2].env.at("HARC_DOMAIN_ID"), "overridden");  // the file's env wins
  EXPECT_EQ(plan[2].env.count("FASTRTPS_DEFAULT_PROFILES_FILE"), 0u);
}

TEST(LaunchPlan, OnlyAStopAfterDependentsProcessWaitsForItsDependentsOnAStop) {
  auto d = parse_deployment(kFile);
  for (const auto& p : launch_plan(d, "nuc", "x.xml", "harc")) EXPECT_TRUE(p.stop_after.empty());
  std::string file = kFile;
  file.replace(file.find("    command: [harc, topic, list]"), 0,
               "    stop_after_dependents: true\n");
  d = parse_deployment(file);
  const auto plan = launch_plan(d, "nuc", "x.xml", "harc");
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[1].name, "tool");
  EXPECT_THAT(plan[1].stop_after, ElementsAre("walker"));  // walker depends_on tool
  EXPECT_TRUE(plan[2].stop_after.empty());
}

TEST(LaunchPlan, OtherHostGetsNoServerAndAllGetsEverything) {
  const auto d = parse_deployment(kFile);
  const auto bbb = launch_plan(d, "bbb", "x.xml", "harc");
  ASSERT_EQ(bbb.size(), 1u);
  EXPECT_EQ(bbb[0].name, "can");
  EXPECT_EQ(bbb[0].respawn.policy, RespawnPolicy::kAlways);
  EXPECT_EQ(bbb[0].env.at("HARC_HOST"), "bbb");
  const auto all = launch_plan(d, "", "x.xml", "harc");
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].name, "discovery_server");
  EXPECT_THAT(all[0].argv, ::testing::Contains("127.0.0.1"));
}

TEST(ChooseHost, ByNameByLocalAddressOrAll) {
  const auto d = parse_deployment(kFile, "t.yaml");
  EXPECT_EQ(choose_host(d, "bbb", false, {}), "bbb");
  EXPECT_EQ(choose_host(d, "", false, {"127.0.0.1", "10.1.0.2"}), "bbb");
  EXPECT_EQ(choose_host(d, "", true, {}), "");
  try {
    choose_host(d, "", false, {"127.0.0.1"});
    FAIL();
  } catch (const DeploymentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no host address is local"));
    EXPECT_THAT(e.what(), HasSubstr("--host NAME (one of nuc, bbb) or --all"));
  }
  EXPECT_THROW(choose_host(d, "", false, {"10.1.0.1", "10.1.0.2"}), DeploymentError);
  EXPECT_THROW(choose_host(d, "zzz", false, {}), DeploymentError);
  EXPECT_THROW(choose_host(d, "nuc", true, {}), DeploymentError);
  const auto one =
      parse_deployment("hosts: {solo: {address: 1.2.3.4}}\nprocesses: [{name: p, command: [x]}]\n");
  EXPECT_EQ(choose_host(one, "", false, {}), "solo");
}

TEST(LaunchPlan, KeystoreAndEnclavesReachEveryChildThroughTheEnvironment) {
  const auto d = parse_deployment(R"(security: {keystore: ks}
hosts: {nuc: {address: 10.1.0.1}}
processes:
  - {name: walker, components: [walker_arbitration], enclave: /friwalk/nuc}
  - {name: tool, command: [harc, topic, list]}
)",
                                  "deploy/f.yaml");
  EXPECT_EQ(d.keystore, "deploy/ks");
  const auto plan = launch_plan(d, "nuc", "/run/f.xml", "/usr/bin/harc");
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].env.at("HARC_SECURITY_KEYSTORE"), "deploy/ks");
  EXPECT_EQ(plan[0].env.at("HARC_SECURITY_ENCLAVE"), "/friwalk/nuc");
  EXPECT_EQ(plan[1].env.at("HARC_SECURITY_ENCLAVE"), "/tool");  // the default: /<process>
  const auto plain = parse_deployment(kFile, "deploy/t.yaml");
  for (const auto& c : launch_plan(plain, "nuc", "/run/t.xml", "/usr/bin/harc"))
    EXPECT_EQ(c.env.count("HARC_SECURITY_KEYSTORE"), 0u) << c.name;
}

TEST(LaunchPlan, BadSecuritySettingsAreFileErrors) {
  const char* head = "hosts: {nuc: {address: 10.1.0.1}}\nprocesses:\n";
  for (const char* bad : {"  - {name: w, components: [x], enclave: walker}\n",
                          "  - {name: w, components: [x], enclave: /a//b}\n",
                          "  - {name: w, components: [x], enclave: /a-b}\n"}) {
    EXPECT_THROW(parse_deployment(std::string(head) + bad), DeploymentError) << bad;
  }
  EXPECT_THROW(
      parse_deployment(std::string("security: {}\n") + head + "  - {name: w, components: [x]}\n"),
      DeploymentError);
  EXPECT_THROW(parse_deployment(std::string("security: {keystore: k, typo: 1}\n") + head +
                                "  - {name: w, components: [x]}\n"),
               DeploymentError);
}

}  // namespace
}  // namespace harc::launch
