// Component skeleton_player — plays one person's skeleton sequence at its frame rate.
//   out: /human/skeleton (harc_msgs/Skeleton, sensor QoS), stamped with the component clock
//   parameters: file (.hsk, or an HA4M-style export with ha4m = true; empty: the synthetic
//        generator), preset (thesis | workcell) / seed / subject / seconds (synthetic), rate_hz,
//        loop, person_id; an HA4M export is mapped to z-up (CameraMount defaults)
//   At the end of the sequence it publishes one "person lost" sample (tracked = false) and
//   starts again when loop is true, so a forecaster resets instead of seeing a teleport.
// harc/skeleton headers (Eigen) first: see skeleton_msg.hpp
#include "harc/skeleton/sequence_io.hpp"
#include "harc/skeleton/skeleton_msg.hpp"
#include "harc/skeleton/synthetic.hpp"
// (keep this order)
#include <harc/runtime/component.hpp>
#include <harc/runtime/registry.hpp>

namespace harc::skeleton {

class SkeletonPlayer final : public harc::Component {
 public:
  explicit SkeletonPlayer(harc::ComponentContext& ctx) : Component(ctx) {
    const std::string file =
        declare_parameter("file", "", "skeleton file to play; empty: generate a synthetic operator",
                          harc::file_path());
    const bool ha4m = declare_parameter("ha4m", false, "file is an HA4M-style Azure Kinect export");
    const std::string preset = declare_parameter("preset", "thesis", "synthetic generator preset",
                                                 harc::one_of({"thesis", "workcell"}));
    const int seed = declare_parameter("seed", 7, "synthetic generator seed", harc::range(0, 1e9));
    const int subject = declare_parameter(
        "subject", 3, "synthetic subject index (3, 7, … are test subjects)", harc::range(0, 1000));
    const double seconds =
        declare_parameter("seconds", 60.0, "synthetic sequence length, s", harc::range(3, 3600));
    const double rate = declare_parameter("rate_hz", 30.0, "publish rate, Hz", harc::range(1, 240));
    loop_ = declare_parameter("loop", true, "start again at the end");
    person_id_ = static_cast<std::uint32_t>(
        declare_parameter("person_id", 1, "person id in the messages", harc::range(0, 1e6)));
    if (listing_only()) return;
    if (!file.empty()) {
      if (ha4m) {
        seq_ = read_ha4m_export_file(file, "ha4m");
        depth_camera_to_z_up(seq_, CameraMount{});  // the frame the models are trained in
      } else {
        seq_ = read_hsk_file(file);
      }
    } else {
      GeneratorConfig g;
      g.preset = parse_preset(preset);
      g.seed = static_cast<std::uint64_t>(seed);
      g.seconds_per_session = seconds;
      seq_ = generate_session(g, sample_subject(g, subject), 0);
    }
    pub_ = create_publisher<harc_msgs::msg::Skeleton>("/human/skeleton", harc::qos::sensor());
    create_timer(harc::from_seconds(1.0 / rate), [this] { tick(); });
  }

 private:
  void tick() {
    if (done_) return;
    const Time stamp = now();
    if (next_ >= seq_.frames.size()) {
      Frame lost;  // all joints not tracked → tracked = false
      pub_.publish(to_msg(lost, stamp, seq_.frame_id, person_id_));
      next_ = 0;
      done_ = !loop_;
      count("loops");
      return;
    }
    pub_.publish(to_msg(seq_.frames[next_++], stamp, seq_.frame_id, person_id_));
    count("published");
  }

  Sequence seq_;
  std::size_t next_ = 0;
  bool loop_ = true, done_ = false;
  std::uint32_t person_id_ = 1;
  harc::Publisher<harc_msgs::msg::Skeleton> pub_;
};

}  // namespace harc::skeleton

HARC_REGISTER_COMPONENT(harc::skeleton::SkeletonPlayer, "skeleton_player")
