// The message of the exception of type Error that `call()` throws, or "(no error)": what
// tests of one-line errors compare against.
#pragma once

#include <string>

namespace curious::testing_support {

template <typename Error, typename Call>
std::string error_of(Call call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace curious::testing_support
