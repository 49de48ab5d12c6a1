// Component semantic_map_publisher — a semantic map file (semantic_map.hpp: YAML + class PNG)
// on /semantic/map (issue 14 item 6).
//   out: /semantic/map  harc_msgs/SemanticMap  latched (a late subscriber gets the map too);
//        published on activation and again whenever map_file changes
//   parameters: map_file (run-time changeable; default: the shipped campus map,
//        components/semantic_prior/maps/campus_demo.yaml under the data root), frame_id
//   counters: maps_published, map_file_refused
// A malformed file is a start-up ConfigError (exit 2) naming the file and line or pixel; at
// run time `harc param set` is refused with that message and the last good map stays latched.
#include <harc/base/data_path.hpp>
#include <harc/base/error.hpp>
#include <harc/msg/semantic.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/registry.hpp>

#include <memory>
#include <optional>

#include "harc/semantic_prior/semantic_map.hpp"
#include "harc/semantic_prior/semantic_msg.hpp"

namespace harc::semantic_prior {

class SemanticMapPublisherComponent final : public Component {
 public:
  explicit SemanticMapPublisherComponent(ComponentContext& ctx) : Component(ctx) {
    const std::string file = declare_parameter(
        "map_file", data_path("components/semantic_prior/maps/campus_demo.yaml"),
        "semantic map YAML (image, resolution, origin, classes); run-time changeable",
        file_path().dynamic());
    frame_id_ = declare_parameter("frame_id", "map", "frame of the map's origin");
    if (listing_only()) return;
    try {
      map_ = read_semantic_map(file);
    } catch (const Error& e) {
      parameter_error("map_file", e.what());
    }
    parameters().set_validator("map_file", [this](const ParameterValue& v) {
      try {
        pending_ = read_semantic_map(std::get<std::string>(v));
        return std::optional<std::string>();
      } catch (const Error& e) {
        count("map_file_refused");
        return std::optional<std::string>(e.what());
      }
    });
    parameters().on_change("map_file", [this](const ParameterValue& v) {
      if (!pending_) return;
      map_ = std::move(*pending_);
      pending_.reset();
      log().info("map_file ", std::get<std::string>(v), ": ", map_.width, " x ", map_.height);
      publish();
    });
    pub_ = create_publisher<harc_msgs::msg::SemanticMap>("/semantic/map", qos::latched());
    log().info("map ", file, ": ", map_.width, " x ", map_.height, " cells of ", map_.resolution,
               " m");
  }

  void on_activate() override { publish(); }

 private:
  void publish() {
    if (pub_.publish(map_to_msg(map_, now(), frame_id_))) count("maps_published");
  }

  std::string frame_id_;
  SemanticMap map_;
  std::optional<SemanticMap> pending_;
  Publisher<harc_msgs::msg::SemanticMap> pub_;
};

}  // namespace harc::semantic_prior

HARC_REGISTER_COMPONENT(harc::semantic_prior::SemanticMapPublisherComponent,
                        "semantic_map_publisher")
