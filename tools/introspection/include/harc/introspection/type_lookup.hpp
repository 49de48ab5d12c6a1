#pragma once
// Resolution of types this binary does not link, over Fast DDS 2.9's TypeLookup service,
// from the TypeInformation their writers advertised (shared/reference/fastdds-2.9.md: the
// built-in register_remote_type crashes on two levels of nesting, so harc walks the types
// itself). The session's discovery listener feeds it; resolve() runs on the tool's thread.
// The participant must run the TypeLookup client (TypeLookupSettings::client).
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <fastrtps/types/DynamicTypePtr.h>
#include <fastrtps/types/TypeObject.h>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace harc::introspection {

class TypeLookup {
 public:
  /// `info` describes `type_name`: a harc description or a Fast DDS writer's discovery data
  /// (listener threads). The latest one wins.
  void advertised(const std::string& type_name,
                  const eprosima::fastrtps::types::TypeInformation& info);
  /// A get_types reply (discovery thread: on_type_discovery with no topic name).
  void reply(const eprosima::fastrtps::types::TypeIdentifier& id,
             const eprosima::fastrtps::types::TypeObject& obj);

  /// Requests the complete TypeObjects of `type_name` and of every type it refers to
  /// (walking members, bases, aliases and collection elements, in as many round trips as
  /// needed — 2.9's dependent_typeids are not transitive) through `participant`, adds them
  /// to the TypeObjectFactory and builds the DynamicType. Returns nullptr and sets `why`
  /// when no TypeInformation for it arrived, or the replies did not, within `timeout`.
  eprosima::fastrtps::types::DynamicType_ptr resolve(
      eprosima::fastdds::dds::DomainParticipant& participant, const std::string& type_name,
      std::chrono::milliseconds timeout, std::string* why);

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::string, eprosima::fastrtps::types::TypeInformation> infos_;  // by type name
  std::vector<
      std::pair<eprosima::fastrtps::types::TypeIdentifier, eprosima::fastrtps::types::TypeObject>>
      replies_;
};

}  // namespace harc::introspection
