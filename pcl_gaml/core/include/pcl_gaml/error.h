#pragma once
/// \file error.h
/// The project's exception types. Every message names the file (when there is one)
/// and the field that was wrong, e.g.
///   "scene_gt.json: field '3/0/cam_R_m2c': expected 9 numbers, got 6".
#include <stdexcept>
#include <string>

namespace pcl_gaml {

/// Base of all pcl_gaml errors. Catch this to handle every failure of the library.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file is missing, unreadable or cannot be written.
class IoError : public Error {
 public:
  IoError(const std::string& path, const std::string& what)
      : Error(path + ": " + what), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A file exists but its content is wrong: corrupt PNG/PLY, malformed JSON/YAML,
/// a missing key, a value of the wrong shape.
class FormatError : public Error {
 public:
  FormatError(const std::string& path, const std::string& field, const std::string& what)
      : Error(path + ": field '" + field + "': " + what), path_(path), field_(field) {}
  const std::string& path() const { return path_; }
  const std::string& field() const { return field_; }

 private:
  std::string path_;
  std::string field_;
};

/// An in-memory argument is invalid: empty or NaN cloud, wrong image size,
/// degenerate geometry, a setter left unset before compute().
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// The answer is "not there": the object was not found in the frame. This is an
/// outcome, not a bug, so callers that batch-process usually catch it separately.
class NotFound : public Error {
 public:
  using Error::Error;
};

}  // namespace pcl_gaml
