// The Foxglove protocol codec against the message shapes of @foxglove/ws-protocol 0.8
// (types.ts), the parameter value mapping and the channel ids.
#include <harc/base/error.hpp>
#include <harc/foxglove_bridge/parameter_json.hpp>
#include <harc/foxglove_bridge/protocol.hpp>
#include <harc/foxglove_bridge/stable_ids.hpp>

#include <gtest/gtest.h>

namespace harc::foxglove {
namespace {

using nlohmann::json;

uint32_t u32_at(const std::string& s, std::size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<uint8_t>(s[at + i])) << (8 * i);
  return v;
}
uint64_t u64_at(const std::string& s, std::size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
    v |= static_cast<uint64_t>(static_cast<uint8_t>(s[at + i])) << (8 * i);
  return v;
}

TEST(FoxgloveProtocol, ServerInfoAndAdvertiseHaveTheFieldsClientsRead) {
  const auto info = json::parse(server_info("harc", {"parameters", "services"}, {"cdr"}, "s1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json({"parameters", "services"}));
  EXPECT_EQ(info["supportedEncodings"], json({"cdr"}));
  EXPECT_EQ(info["sessionId"], "s1");

  const auto adv = json::parse(
      advertise({Channel{3, "/chatter", "cdr", "std_msgs/msg/String", "string data", "ros2idl"}}));
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], 3);
  EXPECT_EQ(adv["channels"][0]["topic"], "/chatter");
  EXPECT_EQ(adv["channels"][0]["schemaName"], "std_msgs/msg/String");
  EXPECT_EQ(adv["channels"][0]["schemaEncoding"], "ros2idl");
  EXPECT_EQ(json::parse(unadvertise({3, 4}))["channelIds"], json({3, 4}));

  ServiceDescription s{7,
                       "/can_bridge/enable",
                       "std_srvs/srv/Trigger",
                       {"cdr", "std_srvs/srv/Trigger_Request", "ros2idl", "rq"},
                       {"cdr", "std_srvs/srv/Trigger_Response", "ros2idl", "rs"}};
  const auto svc = json::parse(advertise_services({s}));
  EXPECT_EQ(svc["services"][0]["request"]["schemaName"], "std_srvs/srv/Trigger_Request");
  EXPECT_EQ(svc["services"][0]["responseSchema"], "rs");
}

TEST(FoxgloveProtocol, StatusSurvivesInvalidUtf8) {
  const auto s = json::parse(status(StatusLevel::kError, std::string("bad \xff byte")));
  EXPECT_EQ(s["level"], 2);
}

TEST(FoxgloveProtocol, BinaryFramesAreLittleEndianWithTheOpcodeFirst) {
  const std::string m = message_data(0x01020304u, 0x1122334455667788ull, "abc");
  ASSERT_EQ(m.size(), 1u + 4 + 8 + 3);
  EXPECT_EQ(m[0], 1);
  EXPECT_EQ(u32_at(m, 1), 0x01020304u);
  EXPECT_EQ(u64_at(m, 5), 0x1122334455667788ull);
  EXPECT_EQ(m.substr(13), "abc");

  const std::string t = time_frame(42);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 2);
  EXPECT_EQ(u64_at(t, 1), 42u);

  const std::string r = service_call_response(5, 6, "cdr", "xy");
  EXPECT_EQ(r[0], 3);
  EXPECT_EQ(u32_at(r, 1), 5u);
  EXPECT_EQ(u32_at(r, 5), 6u);
  EXPECT_EQ(u32_at(r, 9), 3u);
  EXPECT_EQ(r.substr(13), "cdrxy");
}

TEST(FoxgloveProtocol, ParsesClientTextMessages) {
  auto m = parse_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3}]})");
  const auto& sub = std::get<Subscribe>(m);
  ASSERT_EQ(sub.subscriptions.size(), 1u);
  EXPECT_EQ(sub.subscriptions[0].subscription_id, 0u);
  EXPECT_EQ(sub.subscriptions[0].channel_id, 3u);

  m = parse_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  EXPECT_EQ(std::get<Unsubscribe>(m).subscription_ids, (std::vector<uint32_t>{0, 1}));

  m = parse_text(
      R"({"op":"advertise","channels":[{"id":2,"topic":"/x","encoding":"cdr","schemaName":"std_msgs/msg/String"}]})");
  EXPECT_EQ(std::get<ClientAdvertise>(m).channels.at(0).schema_name, "std_msgs/msg/String");

  m = parse_text(R"({"op":"getParameters","parameterNames":["/a.b"],"id":"q"})");
  EXPECT_EQ(std::get<GetParameters>(m).names, std::vector<std::string>{"/a.b"});
  EXPECT_EQ(std::get<GetParameters>(m).id, "q");

  m = parse_text(R"({"op":"setParameters","parameters":[{"name":"/a.b","value":2.5}]})");
  EXPECT_EQ(std::get<SetParameters>(m).parameters.at(0).value, 2.5);
  EXPECT_FALSE(std::get<SetParameters>(m).id);

  m = parse_text(R"({"op":"fetchAsset","uri":"x","requestId":1})");
  EXPECT_EQ(std::get<Unsupported>(m).op, "fetchAsset");
}

TEST(FoxgloveProtocol, RefusesMalformedClientMessagesNamingTheField) {
  EXPECT_THROW(parse_text("{"), FormatError);
  EXPECT_THROW(parse_text("[1]"), FormatError);
  EXPECT_THROW(parse_text(R"({"subscriptions":[]})"), FormatError);
  EXPECT_THROW(parse_text(R"({"op":"subscribe"})"), FormatError);
  EXPECT_THROW(parse_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]})"),
               FormatError);
  EXPECT_THROW(
      parse_text(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":3}]})"),
      FormatError);
  EXPECT_THROW(parse_text(R"({"op":"unsubscribe","subscriptionIds":"0"})"), FormatError);
  try {
    parse_text(R"({"op":"advertise","channels":[{"id":2,"topic":"/x","encoding":"cdr"}]})");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("schemaName"), std::string::npos) << e.what();
  }
  std::string big = R"({"op":"unsubscribe","subscriptionIds":[)";
  for (std::size_t i = 0; i <= kMaxListEntries; ++i) big += (i ? ",1" : "1");
  EXPECT_THROW(parse_text(big + "]}"), FormatError);
}

TEST(FoxgloveProtocol, ParsesClientBinaryFramesAndRefusesShortOnes) {
  std::string data = {1, 9, 0, 0, 0, 'p', 'q'};
  auto m = parse_binary(data);
  EXPECT_EQ(std::get<ClientMessageData>(m).channel_id, 9u);
  EXPECT_EQ(std::get<ClientMessageData>(m).payload, "pq");

  std::string call = {2, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, 'c', 'd', 'r', 'Z'};
  m = parse_binary(call);
  const auto& c = std::get<ServiceCallRequest>(m);
  EXPECT_EQ(c.service_id, 1u);
  EXPECT_EQ(c.call_id, 2u);
  EXPECT_EQ(c.encoding, "cdr");
  EXPECT_EQ(c.payload, "Z");

  EXPECT_THROW(parse_binary(""), FormatError);
  EXPECT_THROW(parse_binary(std::string{1, 9, 0}), FormatError);
  std::string lying = {2, 1, 0, 0, 0, 2, 0, 0, 0, 'x', 'x', 'x', 0x7f, 'c'};
  EXPECT_THROW(parse_binary(lying), FormatError);
  EXPECT_THROW(parse_binary(std::string{9, 0, 0, 0, 0}), FormatError);
}

TEST(FoxgloveParameters, NamesAndValuesMapBothWays) {
  const auto n = split_parameter_name("/demo_talker.rate_hz");
  EXPECT_EQ(n.node, "demo_talker");
  EXPECT_EQ(n.parameter, "rate_hz");
  EXPECT_EQ(join_parameter_name("demo_talker", "rate_hz"), "/demo_talker.rate_hz");
  EXPECT_THROW(split_parameter_name("/demo_talker"), FormatError);
  EXPECT_THROW(split_parameter_name("/.x"), FormatError);
  EXPECT_THROW(split_parameter_name("/a."), FormatError);

  EXPECT_EQ(parameter_to_json("true", 1), json(true));
  EXPECT_EQ(parameter_to_json("42", 2), json(42));
  EXPECT_EQ(parameter_to_json("2.5", 3), json(2.5));
  EXPECT_EQ(parameter_to_json("'Hello World'", 4), json("Hello World"));
  EXPECT_EQ(parameter_to_json("[0.5, 1]", 5), json({0.5, 1.0}));
  EXPECT_EQ(parameter_to_json("[1, 2]", 6), json({1, 2}));
  EXPECT_EQ(parameter_to_json("[a, 'b']", 7), json({"a", "b"}));
  EXPECT_THROW(parameter_to_json("abc", 2), FormatError);
  EXPECT_THROW(parameter_to_json("1", 9), FormatError);

  EXPECT_EQ(json_to_parameter_text(json(2.5)), "2.5");
  EXPECT_EQ(json_to_parameter_text(json("a b")), "\"a b\"");
  EXPECT_EQ(json_to_parameter_text(json({1, 2})), "[1,2]");
  EXPECT_THROW(json_to_parameter_text(json()), FormatError);
  EXPECT_THROW(json_to_parameter_text(json::object()), FormatError);
}

TEST(FoxgloveStableIds, KeepIdsWhileNamesExistAndNeverReuseThem) {
  StableIds ids;
  auto c = ids.update({"a", "b"});
  ASSERT_EQ(c.added.size(), 2u);
  const uint32_t a = ids.id_of("a");
  EXPECT_NE(a, 0u);
  c = ids.update({"a", "c"});
  ASSERT_EQ(c.removed.size(), 1u);
  EXPECT_EQ(c.removed[0].second, "b");
  ASSERT_EQ(c.added.size(), 1u);
  EXPECT_EQ(ids.id_of("a"), a);
  ids.update({"a"});
  c = ids.update({"a", "b"});
  EXPECT_EQ(c.added.at(0).first, 4u);  // b comes back with a new id
  EXPECT_EQ(*ids.key_of(a), "a");
  EXPECT_EQ(ids.key_of(999), nullptr);
}

}  // namespace
}  // namespace harc::foxglove
