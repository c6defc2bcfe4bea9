#pragma once
// The configuration reference, generated from the schema so that the user
// guide cannot drift from the code (docs/config-reference.md is this output;
// a test compares them).
#include <string>

namespace capsflow::config {

std::string explain_markdown();
std::string explain_text();

}  // namespace capsflow::config
