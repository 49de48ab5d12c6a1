// The agent core with /bin/sh children: start, output, status, stop, and each refusal.
#include "harc/launch/agent.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <thread>

namespace harc::launch {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

class AgentTest : public ::testing::Test {
 protected:
  AgentTest() {
    dir_ = std::filesystem::temp_directory_path() / ("harc_agent_test_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    AgentOptions o;
    o.host = "bbb";
    o.harc_exe = "/bin/false";
    o.runtime_dir = dir_.string();
    o.component_known = [](const std::string& t) { return t == "can_bridge"; };
    o.send = [this](const AgentEvent& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.push_back(e);
      cv_.notify_all();
    };
    agent_ = std::make_unique<Agent>(o);
  }
  ~AgentTest() override {
    agent_.reset();
    std::filesystem::remove_all(dir_);
  }
  AgentRequest start(const std::string& text, const std::string& id = "d@laptop:1:2") {
    return AgentRequest{"bbb", AgentVerb::kStart, id, "/srv/d.yaml", text};
  }
  /// The first event of `kind` (waiting up to 10 s), or nullopt.
  std::optional<AgentEvent> wait_for(AgentEventKind kind, const std::string& contains = "") {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<AgentEvent> found;
    cv_.wait_for(lock, 10s, [&] {
      for (const auto& e : events_) {
        if (e.kind == kind && e.text.find(contains) != std::string::npos) {
          found = e;
          return true;
        }
      }
      return false;
    });
    return found;
  }

  std::filesystem::path dir_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<AgentEvent> events_;
  std::unique_ptr<Agent> agent_;
};

constexpr const char* kShell = R"(name: d
hosts: {nuc: {address: 10.0.0.1}, bbb: {address: 10.0.0.2}}
processes:
  - {name: talk, host: bbb, command: [/bin/sh, -c, "echo hello from bbb; exec sleep 30"]}
  - {name: other, host: nuc, command: [/bin/sh, -c, "echo never here"]}
)";

TEST_F(AgentTest, StartsForwardsOutputReportsStatusAndStops) {
  agent_->handle(start(kShell));
  ASSERT_TRUE(wait_for(AgentEventKind::kAccepted));
  const auto line = wait_for(AgentEventKind::kLine, "hello");
  ASSERT_TRUE(line);
  EXPECT_EQ(line->text, "[talk] hello from bbb");
  EXPECT_EQ(line->host, "bbb");
  EXPECT_EQ(line->launch_id, "d@laptop:1:2");
  EXPECT_EQ(agent_->current_launch(), "d@laptop:1:2");
  EXPECT_TRUE(std::filesystem::exists(dir_ / "d-bbb.xml"));
  // A second launch is refused while this one runs.
  agent_->handle(start(kShell, "d@other:9:9"));
  EXPECT_TRUE(wait_for(AgentEventKind::kRefused, "busy"));
  agent_->handle(AgentRequest{"bbb", AgentVerb::kStatus, "d", "", ""});
  EXPECT_TRUE(wait_for(AgentEventKind::kState, "talk"));
  // Stop by the deployment's name, as `harc launch FILE --stop` from another terminal.
  const auto t0 = std::chrono::steady_clock::now();
  agent_->handle(AgentRequest{"bbb", AgentVerb::kStop, "d", "", ""});
  const auto ended = wait_for(AgentEventKind::kEnded);
  ASSERT_TRUE(ended);
  EXPECT_EQ(ended->text, "0");  // a requested stop
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  EXPECT_FALSE(wait_for(AgentEventKind::kLine, "never here"));  // nuc's process is not ours
}

TEST_F(AgentTest, RefusesWhatThisHostCannotRun) {
  const char* head = "hosts: {bbb: {address: 10.0.0.2}}\nprocesses:\n";
  agent_->handle(start(std::string(head) + "  - {name: w, components: [walker_arbitration]}\n"));
  const auto r = wait_for(AgentEventKind::kRefused);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->text, "process 'w': host 'bbb' has no component 'walker_arbitration'");
  events_.clear();
  agent_->handle(start(std::string(head) + "  - {name: p, command: [no_such_program_x]}\n"));
  ASSERT_TRUE(wait_for(AgentEventKind::kRefused, "has no program 'no_such_program_x'"));
  events_.clear();
  agent_->handle(
      start("hosts: {nuc: {address: 10.0.0.1}}\nprocesses: [{name: p, command: [x]}]\n"));
  ASSERT_TRUE(wait_for(AgentEventKind::kRefused, "names no host 'bbb'"));
  events_.clear();
  agent_->handle(start("hosts: [oops"));
  ASSERT_TRUE(wait_for(AgentEventKind::kRefused, "/srv/d.yaml:"));
  EXPECT_EQ(agent_->current_launch(), "");
  // Addressed to another host: ignored, no answer at all.
  events_.clear();
  agent_->handle(AgentRequest{"nuc", AgentVerb::kStart, "x@y:1:1", "/srv/d.yaml", kShell});
  std::this_thread::sleep_for(100ms);
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_TRUE(events_.empty());
}

TEST(AgentProtocol, RoundTripsAndRejectsForeignText) {
  const AgentRequest r{"bbb", AgentVerb::kStart, "d@l:1:2", "/a b/d.yaml", "x: 1\ny:\n  - 2\n"};
  const auto back = decode_request(encode(r));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->host, "bbb");
  EXPECT_EQ(back->verb, AgentVerb::kStart);
  EXPECT_EQ(back->deployment_path, "/a b/d.yaml");
  EXPECT_EQ(back->deployment_text, r.deployment_text);
  const AgentEvent e{"bbb", "d@l:1:2", AgentEventKind::kLine, "[can] multi\nline"};
  const auto eb = decode_event(encode(e));
  ASSERT_TRUE(eb);
  EXPECT_EQ(eb->text, e.text);
  EXPECT_EQ(eb->kind, AgentEventKind::kLine);
  const auto a = decode_announcement(encode(AgentAnnouncement{"nuc", 42, ""}));
  ASSERT_TRUE(a);
  EXPECT_EQ(a->pid, 42);
  for (const char* bad :
       {"", "hello", "harc-agent-1 request", "harc-agent-1 request\nbbb\nfly\nid\np\nt",
        "harc-agent-1 event\nbbb\nid\nexploded\nt", "harc-agent-1 announce\nnuc\nxx\n"}) {
    EXPECT_FALSE(decode_request(bad)) << bad;
    EXPECT_FALSE(decode_event(bad)) << bad;
    EXPECT_FALSE(decode_announcement(bad)) << bad;
  }
  EXPECT_FALSE(decode_request(std::string(kMaxAgentMessageBytes + 1, 'x')));
  EXPECT_TRUE(addresses("friwalk", make_launch_id("friwalk", "laptop", 7, 99)));
  EXPECT_FALSE(addresses("fri", make_launch_id("friwalk", "laptop", 7, 99)));
}

}  // namespace
}  // namespace harc::launch
