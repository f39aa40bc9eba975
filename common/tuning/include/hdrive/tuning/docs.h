// docs/parameters.md, generated from the declaration tables (params.h) the code validates with:
// `hdrive param doc > docs/parameters.md`; a test checks the committed page equals it.
#pragma once

#include <string>

namespace hdrive::tuning {

/// The whole page (Markdown).
[[nodiscard]] std::string parameters_markdown();

}  // namespace hdrive::tuning
