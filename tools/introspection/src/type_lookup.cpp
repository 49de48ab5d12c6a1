#include "harc/introspection/type_lookup.hpp"

#include <fastrtps/types/TypeObjectFactory.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace harc::introspection {

namespace dds = eprosima::fastdds::dds;
namespace xt = eprosima::fastrtps::types;

namespace {

// The hashed (complete) identifiers `id` refers to: itself, or a collection's elements.
void hashed_ids(const xt::TypeIdentifier& id, std::vector<xt::TypeIdentifier>* out) {
  switch (id._d()) {
    case xt::EK_COMPLETE: out->push_back(id); break;
    case xt::TI_PLAIN_SEQUENCE_SMALL: hashed_ids(*id.seq_sdefn().element_identifier(), out); break;
    case xt::TI_PLAIN_SEQUENCE_LARGE: hashed_ids(*id.seq_ldefn().element_identifier(), out); break;
    case xt::TI_PLAIN_ARRAY_SMALL: hashed_ids(*id.array_sdefn().element_identifier(), out); break;
    case xt::TI_PLAIN_ARRAY_LARGE: hashed_ids(*id.array_ldefn().element_identifier(), out); break;
    default: break;  // primitives and strings need nothing
  }
}

// Name and referenced identifiers of a complete TypeObject.
std::string walk(const xt::TypeObject& obj, std::vector<xt::TypeIdentifier>* refs) {
  const auto& c = obj.complete();
  switch (c._d()) {
    case xt::TK_STRUCTURE: {
      const auto& st = c.struct_type();
      hashed_ids(st.header().base_type(), refs);
      for (const auto& m : st.member_seq()) hashed_ids(m.common().member_type_id(), refs);
      return st.header().detail().type_name();
    }
    case xt::TK_ALIAS:
      hashed_ids(c.alias_type().body().common().related_type(), refs);
      return c.alias_type().header().detail().type_name();
    case xt::TK_ENUM: return c.enumerated_type().header().detail().type_name();
    default: return {};
  }
}

}  // namespace

void TypeLookup::advertised(const std::string& type_name, const xt::TypeInformation& info) {
  {
    std::lock_guard<std::mutex> lk(m_);
    infos_[type_name] = info;
  }
  cv_.notify_all();
}

void TypeLookup::reply(const xt::TypeIdentifier& id, const xt::TypeObject& obj) {
  {
    std::lock_guard<std::mutex> lk(m_);
    replies_.emplace_back(id, obj);
  }
  cv_.notify_all();
}

xt::DynamicType_ptr TypeLookup::resolve(dds::DomainParticipant& participant,
                                        const std::string& type_name,
                                        std::chrono::milliseconds timeout, std::string* why) {
  auto* factory = xt::TypeObjectFactory::get_instance();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  xt::TypeIdentifier root;
  {
    // The description may still be on its way (it arrives once the tool matches the
    // describing participant's latched writer).
    std::unique_lock<std::mutex> lk(m_);
    if (!cv_.wait_until(lk, deadline, [&] { return infos_.count(type_name) > 0; })) {
      if (why)
        *why = "no harc participant described " + type_name +
               " and no Fast DDS writer advertised its TypeInformation";
      return xt::DynamicType_ptr();
    }
    root = infos_.at(type_name).complete().typeid_with_size().type_id();
  }
  if (root._d() != xt::EK_COMPLETE) {
    if (why) *why = "the TypeInformation of " + type_name + " carries no complete type identifier";
    return xt::DynamicType_ptr();
  }
  std::vector<xt::TypeIdentifier> wanted{root};
  int round_trips = 0;
  while (!wanted.empty()) {
    xt::TypeIdentifierSeq request;
    for (const auto& id : wanted) {
      if (!factory->get_type_object(&id)) request.push_back(id);
    }
    std::vector<xt::TypeIdentifier> next;
    if (!request.empty()) {
      ++round_trips;
      participant.get_types(request);
      std::unique_lock<std::mutex> lk(m_);
      // Wait until every requested identifier has come back (or time runs out).
      const auto all_back = [&] {
        for (const auto& id : request) {
          bool found = false;
          for (const auto& [rid, robj] : replies_) found = found || rid == id;
          if (!found) return false;
        }
        return true;
      };
      if (!cv_.wait_until(lk, deadline, all_back)) {
        if (why)
          *why = "TypeLookup for " + type_name + " got no complete answer within " +
                 std::to_string(timeout.count()) + " ms (" + std::to_string(round_trips) +
                 " requests)";
        return xt::DynamicType_ptr();
      }
      for (const auto& [rid, robj] : replies_) {
        std::vector<xt::TypeIdentifier> refs;
        const auto name = walk(robj, &refs);
        if (name.empty() || factory->get_type_object(&rid)) continue;
        factory->add_type_object(name, &rid, &robj);
        next.insert(next.end(), refs.begin(), refs.end());
      }
      replies_.clear();
    } else {
      // Known already: still walk it, its members may be unknown.
      for (const auto& id : wanted) walk(*factory->get_type_object(&id), &next);
      if (round_trips == 0 && next.empty()) break;
      std::vector<xt::TypeIdentifier> unknown;
      for (const auto& id : next) {
        if (!factory->get_type_object(&id)) unknown.push_back(id);
      }
      next = unknown;
    }
    wanted = next;
  }
  const auto* obj = factory->get_type_object(&root);
  if (!obj) {
    if (why) *why = "TypeLookup returned no TypeObject for " + type_name;
    return xt::DynamicType_ptr();
  }
  auto dyn = factory->build_dynamic_type(type_name, &root, obj);
  if (!dyn && why) *why = "Fast DDS could not build a dynamic type for " + type_name;
  return dyn;
}

}  // namespace harc::introspection
