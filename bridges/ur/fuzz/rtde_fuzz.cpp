// libFuzzer target: the RTDE codec on arbitrary byte streams (every decoder, both
// protocol versions, the bridge's own output recipe). Must never crash or leak.
#include <cstddef>
#include <cstdint>

#include "harc/ur/robot_state.hpp"
#include "harc/ur/rtde_codec.hpp"

using namespace harc::ur;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const rtde::Recipe recipe{1, output_recipe_names(), output_recipe_types()};
  size_t pos = 0;
  while (pos < size) {
    rtde::Frame f;
    size_t used = 0;
    if (rtde::next_frame(data + pos, size - pos, &f, &used) != rtde::Status::kOk) break;
    pos += used;
    for (int version : {1, 2}) {
      rtde::TextMessage m;
      (void)rtde::decode_text_message(f, version, &m);
      rtde::OutputSetupRequest o;
      (void)rtde::decode_setup_outputs(f, version, &o);
      std::vector<rtde::Value> values;
      if (rtde::decode_data(f, recipe, version >= 2, &values) == rtde::Status::kOk) {
        RobotState s;
        (void)to_robot_state(values, &s);
      }
    }
    uint16_t v;
    (void)rtde::decode_request_protocol_version(f, &v);
    bool accepted;
    (void)rtde::decode_accepted(f, &accepted);
    rtde::ControllerVersion cv;
    (void)rtde::decode_urcontrol_version(f, &cv);
    std::vector<std::string> names;
    (void)rtde::decode_setup_inputs(f, &names);
    for (bool has_id : {false, true}) {
      rtde::SetupReply r;
      if (rtde::decode_setup_reply(f, has_id, &r) == rtde::Status::kOk && r.all_valid()) {
        // A recipe the fuzzer made up, decoded against the rest of the input.
        rtde::Recipe made{r.recipe_id, std::vector<std::string>(r.types.size(), "x"),
                          r.data_types()};
        rtde::Frame rest{'U', data + pos, size - pos};
        std::vector<rtde::Value> values;
        (void)rtde::decode_data(rest, made, has_id, &values);
      }
    }
  }
  return 0;
}
