// Shared by the fuzz targets: what a reader may do with arbitrary bytes. It may refuse them with
// an InputError (the one-line message the command line prints); any other exception, a crash, a
// sanitizer report, a leak, a hang or an allocation over the fuzzer's limits is a defect.
#pragma once

#include "vehsim/core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace vehsim::fuzz {

template <class Read>
int accept_or_refuse(const std::uint8_t* data, std::size_t size, Read&& read) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    read(text);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace vehsim::fuzz
