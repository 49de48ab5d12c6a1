// demo_listener: prints what arrives on /chatter, like ROS 2's demo_nodes_cpp listener.
#include <harc/msg/common.hpp>
#include <harc/runtime/component.hpp>

namespace harc::demo {

class Listener final : public Component {
 public:
  explicit Listener(ComponentContext& ctx) : Component(ctx) {
    const auto topic = declare_parameter<std::string>("topic", "/chatter", "topic to listen on");
    create_subscription<std_msgs::msg::String>(topic, qos::reliable(),
                                               [this](const std_msgs::msg::String& msg) {
                                                 log().info("I heard: [", msg.data(), "]");
                                                 count("received");
                                               });
  }
};

}  // namespace harc::demo

HARC_REGISTER_COMPONENT(harc::demo::Listener, "demo_listener")
