// A calibration reader's answer as the library's one error shape (core/status.h): kNotFound when
// the file is not there, kBadInput when it is there but not a usable calibration.
#pragma once

#include "camruler/core/status.h"

#include <filesystem>
#include <string>
#include <utility>
#include <variant>

namespace camruler::io {

template <class T>
Result<T> calibration_result(std::variant<T, std::string> read, const std::string& path) {
  if (auto* reason = std::get_if<std::string>(&read)) {
    std::error_code ec;
    const bool exists = std::filesystem::exists(path, ec);
    return Error{exists ? Status::kBadInput : Status::kNotFound, std::move(*reason)};
  }
  return std::get<T>(std::move(read));
}

}  // namespace camruler::io
