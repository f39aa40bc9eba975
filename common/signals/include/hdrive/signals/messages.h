// Middleware-free mirrors of the topics in idl/hdrive.idl. Each message's field list (type, name,
// unit, description) is generated from the IDL at configure time (message_table.h); that list
// declares the struct, names the log columns (hdrive/log) and drives the field-by-field copy to
// and from a vendor's generated type. tests/signals checks the generator against the IDL.
#pragma once

#include <cstdint>

#include "hdrive/signals/enums.h"
// The field lists (HDRIVE_FIELDS_<Type>(F), F(type, name, unit, description)), HDRIVE_MESSAGES(X)
// and HDRIVE_TOPICS(T), generated from idl/hdrive.idl and idl/topics.table (macros only).
#include "hdrive/signals/message_table.h"
#include "hdrive/signals/text.h"

namespace hdrive::signals {

using u64 = std::uint64_t;
using u32 = std::uint32_t;

#define HDRIVE_DECLARE_FIELD(type, name, unit, description) type name{};

#define HDRIVE_DECLARE_MESSAGE(Name, LIST, idl_name, topic) \
  struct Name {                                             \
    LIST(HDRIVE_DECLARE_FIELD)                              \
  };
HDRIVE_MESSAGES(HDRIVE_DECLARE_MESSAGE)
#undef HDRIVE_DECLARE_MESSAGE

}  // namespace hdrive::signals
