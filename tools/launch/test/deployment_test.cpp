#include "harc/launch/deployment.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace harc::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const char* kTwoHost = R"(name: two_host
domain_id: 17
discovery:
  mode: unicast
  lease_duration_s: 6
hosts:
  nuc: {address: 10.77.0.1, role: compute}
  bbb:
    address: 10.77.0.2
    role: bridge
processes:
  - name: walker
    host: nuc
    components: [walker_arbitration, semantic_prior]
    parameters: [params/walker.yaml]
    env: {HARC_LOG: debug}
    respawn: {policy: on_failure, max_restarts: 3, backoff_ms: 200, backoff_max_ms: 1000}
    depends_on: [can]
  - name: can
    host: bbb
    components: can_bridge
    respawn: always
  - name: logger
    host: nuc
    command: [/bin/sh, -c, "echo hi"]
)";

// Parses and returns the error, failing the test when there is none.
DeploymentError error_of(const std::string& text) {
  try {
    parse_deployment(text, "deploy/x.yaml");
  } catch (const DeploymentError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return DeploymentError("", 0, "");
}

TEST(Deployment, ParsesEveryField) {
  const auto d = parse_deployment(kTwoHost, "deploy/two_host.yaml");
  EXPECT_EQ(d.name, "two_host");
  EXPECT_EQ(d.domain_id, 17);
  EXPECT_EQ(d.discovery.mode, DiscoveryMode::kUnicast);
  EXPECT_DOUBLE_EQ(d.discovery.lease_duration_s, 6.0);
  ASSERT_EQ(d.hosts.size(), 2u);
  EXPECT_EQ(d.hosts[1].name, "bbb");
  EXPECT_EQ(d.hosts[1].address, "10.77.0.2");
  EXPECT_EQ(d.hosts[1].role, "bridge");
  EXPECT_EQ(d.hosts[1].line, 8);
  ASSERT_EQ(d.processes.size(), 3u);
  const auto& w = d.processes[0];
  EXPECT_THAT(w.components, ElementsAre("walker_arbitration", "semantic_prior"));
  EXPECT_THAT(w.parameters, ElementsAre("deploy/params/walker.yaml"));  // relative to the file
  EXPECT_EQ(w.env.at("HARC_LOG"), "debug");
  EXPECT_EQ(w.respawn.policy, RespawnPolicy::kOnFailure);
  EXPECT_EQ(w.respawn.max_restarts, 3);
  EXPECT_EQ(w.respawn.backoff_ms, 200);
  EXPECT_EQ(w.respawn.backoff_max_ms, 1000);
  EXPECT_THAT(w.depends_on, ElementsAre("can"));
  EXPECT_EQ(w.line, 12);
  EXPECT_THAT(d.processes[1].components, ElementsAre("can_bridge"));
  EXPECT_EQ(d.processes[1].respawn.policy, RespawnPolicy::kAlways);
  EXPECT_THAT(d.processes[2].command, ElementsAre("/bin/sh", "-c", "echo hi"));
  EXPECT_EQ(d.processes[2].respawn.policy, RespawnPolicy::kNever);
}

TEST(Deployment, StartOrderPutsDependenciesFirstAndKeepsFileOrderOtherwise) {
  const auto d = parse_deployment(kTwoHost);
  std::vector<std::string> names;
  for (const auto* p : start_order(d, "")) names.push_back(p->name);
  EXPECT_THAT(names, ElementsAre("can", "walker", "logger"));
  names.clear();
  for (const auto* p : start_order(d, "nuc")) names.push_back(p->name);
  EXPECT_THAT(names, ElementsAre("walker", "logger"));
  EXPECT_THROW(start_order(d, "nope"), DeploymentError);
}

TEST(Deployment, SingleHostNeedsNoHostKeyPerProcess) {
  const auto d = parse_deployment(
      "hosts: {local: {address: 127.0.0.1}}\n"
      "processes: [{name: a, command: [true]}]\n");
  EXPECT_EQ(d.processes[0].host, "local");
  EXPECT_EQ(d.discovery.mode, DiscoveryMode::kMulticast);
}

TEST(Deployment, YamlSyntaxErrorNamesTheLine) {
  const auto e = error_of("hosts:\n  a: {address: 1.2.3.4\nprocesses: []\n");
  EXPECT_EQ(e.file(), "deploy/x.yaml");
  EXPECT_GE(e.line(), 2);
  EXPECT_THAT(e.what(), HasSubstr("deploy/x.yaml:"));
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
}

TEST(Deployment, UnknownKeyIsAnErrorListingTheExpectedKeys) {
  const auto e = error_of(
      "hosts: {a: {address: 1.2.3.4}}\n"
      "processes:\n"
      "  - name: p\n"
      "    command: [x]\n"
      "    depend_on: [q]\n");
  EXPECT_EQ(e.line(), 5);
  EXPECT_THAT(e.message(), HasSubstr("unknown key 'depend_on'"));
  EXPECT_THAT(e.message(), HasSubstr("depends_on"));
}

TEST(Deployment, WrongShapesSayWhatWasExpected) {
  auto e = error_of("hosts: [a, b]\nprocesses: []\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_THAT(e.message(), HasSubstr("expected a mapping"));
  e = error_of("hosts: {a: {address: 1.2.3}}\nprocesses: [{name: p, command: [x]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("not an IPv4 address"));
  e = error_of("hosts: {a: {address: 1.2.3.4}}\nprocesses: {name: p}\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_THAT(e.message(), HasSubstr("expected a list"));
  e = error_of("hosts: {a: {address: 1.2.3.4}}\nprocesses:\n  - name: p\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_THAT(e.message(), HasSubstr("exactly one of 'components"));
}

TEST(Deployment, RejectsOutOfRangeAndNonNumericValues) {
  auto e = error_of(
      "domain_id: 300\nhosts: {a: {address: 1.2.3.4}}\nprocesses: [{name: p, command: [x]}]\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_THAT(e.message(), HasSubstr("out of range [0, 232]"));
  e = error_of(
      "domain_id: seven\nhosts: {a: {address: 1.2.3.4}}\nprocesses: [{name: p, command: [x]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("expected an integer"));
  e = error_of(
      "hosts: {a: {address: 1.2.3.4}}\n"
      "processes:\n"
      "  - name: p\n"
      "    command: [x]\n"
      "    respawn: {backoff_ms: 500, backoff_max_ms: 100}\n");
  EXPECT_EQ(e.line(), 5);
  EXPECT_THAT(e.message(), HasSubstr("below backoff_ms"));
  e = error_of(
      "discovery: {mode: server}\nhosts: {a: {address: 1.2.3.4}}\nprocesses: [{name: p, command: "
      "[x]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("needs 'host: NAME'"));
  e = error_of(
      "discovery: broadcast\nhosts: {a: {address: 1.2.3.4}}\nprocesses: [{name: p, command: "
      "[x]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("not one of multicast, unicast, server"));
}

TEST(Deployment, RejectsUnknownHostsDuplicatesAndBadDependencies) {
  const std::string hosts = "hosts: {a: {address: 1.2.3.4}, b: {address: 1.2.3.5}}\n";
  auto e = error_of(hosts + "processes: [{name: p, host: c, command: [x]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("unknown host 'c' (hosts: a, b)"));
  e = error_of(hosts + "processes: [{name: p, command: [x]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("missing 'host'"));
  e = error_of(
      hosts +
      "processes:\n - {name: p, host: a, command: [x]}\n - {name: p, host: a, command: [x]}\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_THAT(e.message(), HasSubstr("defined twice"));
  e = error_of(hosts + "processes: [{name: p, host: a, command: [x], depends_on: [q]}]\n");
  EXPECT_THAT(e.message(), HasSubstr("unknown process 'q'"));
  e = error_of(hosts +
               "processes:\n"
               " - {name: p, host: a, command: [x], depends_on: [q]}\n"
               " - {name: q, host: a, command: [x], depends_on: [r]}\n"
               " - {name: r, host: b, command: [x], depends_on: [p]}\n");
  EXPECT_THAT(e.message(), HasSubstr("dependency cycle: p -> q -> r -> p"));
}

// A chain p0 <- p1 <- ... <- p{n-1} (each depends on the one before), optionally closed
// into a cycle by p0 depending on the last.
std::string chain(int n, bool cycle) {
  std::string t = "hosts: {a: {address: 127.0.0.1}}\nprocesses:\n";
  for (int i = 0; i < n; ++i) {
    t += "  - {name: p" + std::to_string(i) + ", command: [x]";
    if (i > 0) t += ", depends_on: [p" + std::to_string(i - 1) + "]";
    if (i == 0 && cycle) t += ", depends_on: [p" + std::to_string(n - 1) + "]";
    t += "}\n";
  }
  return t;
}

TEST(Deployment, LongDependencyChainsAreCheckedWithoutRecursion) {
  // 60 000 deep: a recursive check overflowed the stack here.
  const auto d = parse_deployment(chain(60000, false));
  const auto order = start_order(d, "a");
  ASSERT_EQ(order.size(), 60000u);
  EXPECT_EQ(order.front()->name, "p0");
  EXPECT_EQ(order.back()->name, "p59999");
  for (std::size_t i = 0; i < order.size(); ++i) {
    ASSERT_EQ(order[i]->name, "p" + std::to_string(i));
  }
  const auto e = error_of(chain(60000, true));
  EXPECT_THAT(e.message(), HasSubstr("dependency cycle: p0 -> p59999 -> p59998"));
  EXPECT_THAT(e.message(), HasSubstr("... (59984 more) -> "));
  EXPECT_THAT(e.message(), HasSubstr("p2 -> p1 -> p0"));
  EXPECT_LT(e.message().size(), 400u);
}

TEST(Deployment, StartOrderKeepsFileOrderAmongReadyProcesses) {
  const auto d = parse_deployment(
      "hosts: {a: {address: 1.2.3.4}}\nprocesses:\n"
      " - {name: c, command: [x], depends_on: [b, b]}\n"
      " - {name: b, command: [x]}\n"
      " - {name: a, command: [x]}\n"
      " - {name: d, command: [x], depends_on: [a]}\n");
  std::vector<std::string> names;
  for (const auto* p : start_order(d, "")) names.push_back(p->name);
  EXPECT_THAT(names, ElementsAre("b", "c", "a", "d"));
}

TEST(Deployment, ListsAndNamesAreBounded) {
  const std::string head = "hosts: {a: {address: 1.2.3.4}}\nprocesses:\n";
  std::string args;
  for (int i = 0; i < 5000; ++i) args += (i ? ", " : "") + std::string("x");
  auto e = error_of(head + " - {name: p, command: [" + args + "]}\n");
  EXPECT_THAT(e.message(), HasSubstr("command: 5000 entries, more than the limit of 4096"));
  e = error_of(head + " - {name: " + std::string(101, 'p') + ", command: [x]}\n");
  EXPECT_THAT(e.message(), HasSubstr("101 characters, more than the limit of 100"));
}

TEST(Deployment, LoadNamesAMissingFile) {
  try {
    load_deployment("/nonexistent/dir/file.yaml");
    FAIL() << "no error";
  } catch (const DeploymentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/file.yaml: cannot read"));
  }
}

TEST(Deployment, ErrorsNameFileLineAndColumn) {
  // A check of the deployment's own, in its words, at the value it is about.
  auto e = error_of(
      "hosts:\n  local: {address: 127.0.0.1}\nprocesses:\n  - name: p\n    components: x\n"
      "    respawn: {policy: sometimes}\n");
  EXPECT_STREQ(e.what(),
               "deploy/x.yaml:6:23: process 'p' respawn: policy 'sometimes' is not one of never, "
               "on_failure, always");
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.column(), 23);
  // One of harc::yaml's checks (numbers, keys, shapes), named by its path in the file.
  e = error_of(
      "domain_id: 300\nhosts: {a: {address: 1.2.3.4}}\nprocesses: [{name: p, command: [x]}]\n");
  EXPECT_STREQ(e.what(), "deploy/x.yaml:1:12: domain_id: 300 is out of range [0, 232]");
  EXPECT_EQ(e.file(), "deploy/x.yaml");
  EXPECT_EQ(e.column(), 12);
  EXPECT_EQ(e.message(), "domain_id: 300 is out of range [0, 232]");
}

TEST(Deployment, StrictScalars) {
  const std::string rest = "hosts: {a: {address: 1.2.3.4}}\nprocesses: [{name: p, command: [x]}]\n";
  EXPECT_EQ(parse_deployment("domain_id: 010\n" + rest).domain_id, 10);  // decimal, not octal
  EXPECT_THAT(error_of("domain_id: \"7\"\n" + rest).message(), HasSubstr("expected an integer"));
  EXPECT_THAT(error_of("discovery: {shared_memory: yes}\n" + rest).message(),
              HasSubstr("expected true or false"));
  // The one-word form of server discovery needs a host too.
  EXPECT_THAT(error_of("discovery: server\n" + rest).message(), HasSubstr("needs 'host: NAME'"));
}

// Only a regular file of bounded size is read: a device or a FIFO must not hang the
// launcher or fill its memory.
TEST(Deployment, LoadRefusesDevicesAndFifos) {
  try {
    load_deployment("/dev/zero");
    FAIL() << "no error";
  } catch (const DeploymentError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_THAT(e.what(),
                HasSubstr("/dev/zero: cannot read the deployment file: not a regular file"));
  }
  char dir[] = "/tmp/harc_deployment_testXXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string fifo = std::string(dir) + "/deploy.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_deployment(fifo);  // no writer: a blocking open would wait forever
    ADD_FAILURE() << "no error";
  } catch (const DeploymentError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr(fifo + ": cannot read the deployment file: not a regular file"));
  }
  std::remove(fifo.c_str());
  ::rmdir(dir);
}

}  // namespace
}  // namespace harc::launch
