#pragma once
// One exception base for the skeleton forecaster library: every caller-input error (bad file,
// wrong layout, NaN, empty training set, model of another version) is a SkeletonError whose
// message carries the offending values.
#include <harc/base/error.hpp>

#include <string>

namespace harc::skeleton {

class SkeletonError : public Error {
 public:
  explicit SkeletonError(const std::string& what) : Error(what) {}
};

}  // namespace harc::skeleton
