// demo_talker: publishes std_msgs/String on /chatter, like ROS 2's demo_nodes_cpp talker.
#include <harc/msg/common.hpp>
#include <harc/runtime/component.hpp>

namespace harc::demo {

class Talker final : public Component {
 public:
  explicit Talker(ComponentContext& ctx) : Component(ctx) {
    const auto topic = declare_parameter<std::string>("topic", "/chatter", "topic to publish on");
    const double rate =
        declare_parameter("rate_hz", 2.0, "messages per second", range(0.01, 10000.0));
    text_ = declare_parameter<std::string>("text", "Hello World",
                                           "message text; a counter is appended");
    publisher_ = create_publisher<std_msgs::msg::String>(topic, qos::reliable());
    create_timer(from_seconds(1.0 / rate), [this] { publish(); });
  }

 private:
  void publish() {
    std_msgs::msg::String msg;
    msg.data(text_ + ": " + std::to_string(++count_));
    log().info("Publishing: '", msg.data(), "'");
    publisher_.publish(msg);
    Component::count("published");
  }

  std::string text_;
  uint64_t count_ = 0;
  Publisher<std_msgs::msg::String> publisher_;
};

}  // namespace harc::demo

HARC_REGISTER_COMPONENT(harc::demo::Talker, "demo_talker")
