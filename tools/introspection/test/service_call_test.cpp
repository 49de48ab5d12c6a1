// Service type names for generic calls (harc service call, foxglove_bridge's callService).
#include <harc/base/error.hpp>
#include <harc/introspection/service_call.hpp>

#include <gtest/gtest.h>

namespace harc::introspection {
namespace {

TEST(ServiceCall, WireTypesOfAServiceType) {
  const auto t = service_wire_types("std_srvs/srv/Trigger");
  EXPECT_EQ(t.request, "std_srvs::srv::dds_::Trigger_Request_");
  EXPECT_EQ(t.response, "std_srvs::srv::dds_::Trigger_Response_");
  EXPECT_EQ(service_wire_types("std_srvs::srv::dds_::Trigger_").request, t.request);
  EXPECT_TRUE(service_wire_types("std_msgs/msg/String").request.empty());
  EXPECT_TRUE(service_wire_types("nonsense").request.empty());
}

TEST(ServiceCall, ServiceTypeOfARequestType) {
  EXPECT_EQ(service_type_of_request("harc_msgs::srv::dds_::SetParameters_Request_"),
            "harc_msgs/srv/SetParameters");
  EXPECT_EQ(service_type_of_request("std_srvs::srv::dds_::Trigger_Response_"), "");
  EXPECT_EQ(service_type_of_request("std_msgs::msg::dds_::String_"), "");
}

TEST(ServiceCall, OnlyHarcTypesHaveACodec) {
  EXPECT_NO_THROW(CdrServiceCall("std_srvs::srv::dds_::Trigger_Request_",
                                 "std_srvs::srv::dds_::Trigger_Response_"));
  EXPECT_THROW(CdrServiceCall("foo::srv::dds_::Bar_Request_", "foo::srv::dds_::Bar_Response_"),
               InvalidArgument);
}

}  // namespace
}  // namespace harc::introspection
