#pragma once
// Reading a file a scene key points at: an input error of the reader (which knows the file, not
// the key) is reported as the key's, "origin: key: file: what (accepted: ...)", so that the user
// sees which setting to change.
#include <string>
#include <utility>

#include "cermet/io/errors.hpp"
#include "cermet/io/parameters.hpp"

namespace cermet::io {

/// Returns read(); an InputError it throws is rethrown with the origin and name of `key` first.
template <class Read>
auto read_for_key(const Parameters& params, const std::string& key, Read&& read) {
  try {
    return std::forward<Read>(read)();
  } catch (const InputError& e) {
    throw InputError(params.origin(key) + ": " + key + ": " + e.what());
  }
}

}  // namespace cermet::io
