#pragma once
// The one message for a key the schema does not know (a scene line, --set, a study's --vary): the
// nearest known key or section by edit distance ("did you mean ...?"), then the keys of the
// section, so that a typo is one look away from its fix.
#include <string>

#include "cermet/io/parameters.hpp"

namespace cermet::io {

/// Throws InputError "origin: key: what; did you mean K? (accepted: keys of [section]: ...)".
[[noreturn]] void throw_unknown_key(const ParameterSchema& schema, const std::string& key,
                                    const std::string& origin,
                                    const std::string& what = "unknown key");

}  // namespace cermet::io
