#include "harc/introspection/dds_types.hpp"

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <harc/msg/type_registry.hpp>

#include <cstring>
#include <map>
#include <mutex>

#include "harc/introspection/cdr_codec.hpp"

namespace harc::introspection {

namespace rtps = eprosima::fastrtps::rtps;
namespace types = eprosima::fastrtps::types;

RawType::RawType(const std::string& wire_name, uint32_t typical_size) {
  setName(wire_name.c_str());
  m_typeSize = typical_size + 4;
  m_isGetKeyDefined = false;
  // Matching goes by type name: a raw endpoint claims no TypeObject of its own.
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto& bytes = *static_cast<RawBytes*>(data);
  if (bytes.size() < 4) return false;  // not even an encapsulation header
  if (payload->max_size < bytes.size()) payload->reserve(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<uint32_t>(bytes.size());
  payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
  return true;
}

bool RawType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto& bytes = *static_cast<RawBytes*>(data);
  bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<uint32_t>(static_cast<RawBytes*>(data)->size()); };
}

void* RawType::createData() { return new RawBytes(); }
void RawType::deleteData(void* data) { delete static_cast<RawBytes*>(data); }
bool RawType::getKey(void*, rtps::InstanceHandle_t*, bool) { return false; }

types::DynamicType_ptr linked_dynamic_type(const std::string& wire_name) {
  const auto* entry = msg::TypeRegistry::instance().find(wire_name);
  if (!entry) return types::DynamicType_ptr();
  entry->register_type_objects();
  auto* f = types::TypeObjectFactory::get_instance();
  const auto* id = f->get_type_identifier(wire_name, true);
  const auto* obj = f->get_type_object(wire_name, true);
  if (!id || !obj) return types::DynamicType_ptr();
  return f->build_dynamic_type(wire_name, id, obj);
}

namespace {

TypeDescPtr describe_rec(const types::DynamicType_ptr& t,
                         std::map<const void*, TypeDescPtr>& memo) {
  using K = TypeDesc::Kind;
  if (!t) throw CodecError("type description is incomplete (a member has no type)");
  auto it = memo.find(t.get());
  if (it != memo.end()) return it->second;
  auto d = std::make_shared<TypeDesc>();
  d->name = t->get_name();
  const auto* td = t->get_type_descriptor();
  switch (t->get_kind()) {
    case types::TK_BOOLEAN: d->kind = K::kBool; break;
    case types::TK_BYTE: d->kind = K::kByte; break;
    case types::TK_CHAR8: d->kind = K::kChar; break;
    case types::TK_INT16: d->kind = K::kInt16; break;
    case types::TK_UINT16: d->kind = K::kUInt16; break;
    case types::TK_INT32: d->kind = K::kInt32; break;
    case types::TK_UINT32: d->kind = K::kUInt32; break;
    case types::TK_INT64: d->kind = K::kInt64; break;
    case types::TK_UINT64: d->kind = K::kUInt64; break;
    case types::TK_FLOAT32: d->kind = K::kFloat32; break;
    case types::TK_FLOAT64: d->kind = K::kFloat64; break;
    case types::TK_STRING8: d->kind = K::kString; break;
    case types::TK_ALIAS: return describe_rec(td->get_base_type(), memo);
    case types::TK_ENUM: {
      d->kind = K::kEnum;
      std::map<types::MemberId, types::DynamicTypeMember*> members;
      t->get_all_members(members);
      for (const auto& [id, m] : members) d->enumerators[static_cast<uint32_t>(id)] = m->get_name();
      break;
    }
    case types::TK_STRUCTURE: {
      d->kind = K::kStruct;
      // CDR lays a derived struct's base members first.
      if (auto base = td->get_base_type()) {
        auto b = describe_rec(base, memo);
        d->members = b->members;
      }
      std::map<types::MemberId, types::DynamicTypeMember*> members;
      t->get_all_members(members);
      for (const auto& [id, m] : members) {
        d->members.emplace_back(m->get_name(), describe_rec(m->get_descriptor()->get_type(), memo));
      }
      break;
    }
    case types::TK_SEQUENCE:
      d->kind = K::kSequence;
      d->element = describe_rec(td->get_element_type(), memo);
      break;
    case types::TK_ARRAY:
      d->kind = K::kArray;
      d->length = td->get_total_bounds();
      d->element = describe_rec(td->get_element_type(), memo);
      break;
    default: {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", t->get_kind());
      throw CodecError(
          "type " + d->name + " has kind " + buf +
          " (union, map, bitset, wide string or long double), which harc cannot print");
    }
  }
  memo[t.get()] = d;
  return d;
}

}  // namespace

TypeDescPtr describe(const types::DynamicType_ptr& type) {
  std::map<const void*, TypeDescPtr> memo;
  return describe_rec(type, memo);
}

std::string schema_text(const std::string& wire_name) {
  return msg::TypeRegistry::instance().ros2idl_schema(wire_name);
}

}  // namespace harc::introspection
