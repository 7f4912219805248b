#pragma once
/// \file bop_results.h
/// BOP challenge results CSV: `scene_id,im_id,obj_id,score,R,t,time`, one estimate a line.
/// R is 9 numbers row-major separated by spaces, t is in millimetres separated by spaces,
/// time is the seconds the image took (-1 when unknown), as the BOP toolkit expects.
#include <string>
#include <vector>

#include "pcl_gaml/pose.h"

namespace pcl_gaml::eval {

/// One pose estimate. The pose is in metres in memory; the file holds t in mm.
struct BopResult {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 1.0;
  Pose object_to_camera;
  double time = -1.0;  ///< seconds, -1 when unknown
};

/// The CSV text (header line, then one line per result).
///
///   std::string text = formatBopResults(results);
std::string formatBopResults(const std::vector<BopResult>& results);

/// Parses CSV text. `source` names the file in errors. Throws FormatError with field
/// "line L, column C (name)" when the header is wrong, a line has the wrong number of
/// columns, a number does not parse, R is not 9 numbers or t not 3.
std::vector<BopResult> parseBopResults(const std::string& text, const std::string& source);

/// Writes the CSV atomically (io::writeFileAtomically); IoError when it cannot.
void writeBopResults(const std::string& path, const std::vector<BopResult>& results);

/// Reads and parses a CSV; IoError when unreadable, FormatError as parseBopResults.
std::vector<BopResult> readBopResults(const std::string& path);

}  // namespace pcl_gaml::eval
