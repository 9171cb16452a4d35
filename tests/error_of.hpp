#pragma once
// The message of the exception that f throws, "" when it throws none: the tests compare what an error says.
#include <exception>
#include <string>

namespace eco::test {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace eco::test
