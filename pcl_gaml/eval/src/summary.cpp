#include "pcl_gaml/eval/summary.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/io/atomic_file.h"

namespace pcl_gaml::eval {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double percent(int n, int total) { return total == 0 ? 0.0 : 100.0 * n / total; }

std::string fmt(double v, const char* nan = "nan") {
  if (std::isnan(v)) return nan;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

void appendTable(std::ostringstream& os, const std::string& title,
                 const std::vector<GroupStats>& rows) {
  if (rows.empty()) return;
  os << "## " << title << "\n\n"
     << "| group | images | found | ADD-0.1d % | ADD-S-0.1d % | ADD(-S)-0.1d % | AUC ADD % | "
        "AUC ADD-S % | MSSD-0.1d % |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& s : rows)
    os << "| " << s.name << " | " << s.images << " | " << s.found << " | " << fmt(s.add_01d)
       << " | " << fmt(s.adds_01d) << " | " << fmt(s.add_s_01d) << " | " << fmt(s.auc_add)
       << " | " << fmt(s.auc_adds) << " | " << fmt(s.mssd_01d, "n/a") << " |\n";
  os << "\n";
}

void appendCsv(std::ostringstream& os, const std::string& kind,
               const std::vector<GroupStats>& rows) {
  for (const auto& s : rows)
    os << kind << ',' << s.name << ',' << s.images << ',' << s.found << ',' << fmt(s.add_01d)
       << ',' << fmt(s.adds_01d) << ',' << fmt(s.add_s_01d) << ',' << fmt(s.auc_add) << ','
       << fmt(s.auc_adds) << ',' << fmt(s.mssd_01d) << '\n';
}

}  // namespace

void ResultSummary::add(const ImageResult& r) {
  const std::string where = "ResultSummary: obj_id " + std::to_string(r.obj_id) + ": field ";
  if (!(r.diameter > 0.0)) throw InvalidInput(where + "'diameter': must be > 0");
  if (r.found) {
    if (!(r.add >= 0.0)) throw InvalidInput(where + "'add': must be a number >= 0");
    if (!(r.adds >= 0.0)) throw InvalidInput(where + "'adds': must be a number >= 0");
    if (r.mssd < 0.0 || std::isinf(r.mssd)) throw InvalidInput(where + "'mssd': must be >= 0 (or NaN: not measured)");
  }
  results_.push_back(r);
}

GroupStats ResultSummary::statsOf(const std::string& name,
                                  const std::vector<ImageResult>& results) {
  GroupStats s;
  s.name = name;
  s.images = static_cast<int>(results.size());
  int add_ok = 0, adds_ok = 0, add_s_ok = 0, mssd_ok = 0;
  bool mssd_known = true;
  std::vector<double> add_errors, adds_errors;
  for (const auto& r : results) {
    const double add = r.found ? r.add : kInf;
    const double adds = r.found ? r.adds : kInf;
    s.found += r.found;
    const double limit = 0.1 * r.diameter;
    add_ok += add < limit;
    adds_ok += adds < limit;
    add_s_ok += (r.symmetric ? adds : add) < limit;
    mssd_known = mssd_known && (!r.found || !std::isnan(r.mssd));
    mssd_ok += r.found && r.mssd < limit;
    add_errors.push_back(add);
    adds_errors.push_back(adds);
  }
  s.add_01d = percent(add_ok, s.images);
  s.adds_01d = percent(adds_ok, s.images);
  s.add_s_01d = percent(add_s_ok, s.images);
  s.mssd_01d = mssd_known ? percent(mssd_ok, s.images) : std::numeric_limits<double>::quiet_NaN();
  s.auc_add = 100.0 * accuracyAuc(add_errors);
  s.auc_adds = 100.0 * accuracyAuc(adds_errors);
  return s;
}

std::vector<GroupStats> ResultSummary::perObject() const {
  std::map<int, std::vector<ImageResult>> groups;
  for (const auto& r : results_) groups[r.obj_id].push_back(r);
  std::vector<GroupStats> out;
  for (const auto& [id, rs] : groups) out.push_back(statsOf("obj_" + std::to_string(id), rs));
  return out;
}

std::vector<GroupStats> ResultSummary::perCategory() const {
  std::map<std::string, std::vector<ImageResult>> groups;
  for (const auto& r : results_) groups[r.category.empty() ? "unknown" : r.category].push_back(r);
  std::vector<GroupStats> out;
  for (const auto& [name, rs] : groups) out.push_back(statsOf(name, rs));
  return out;
}

std::vector<GroupStats> ResultSummary::perSplit() const {
  std::vector<ImageResult> intra, cross;
  for (const auto& r : results_) (r.novel_category ? cross : intra).push_back(r);
  std::vector<GroupStats> out;
  if (!intra.empty()) out.push_back(statsOf("intra", intra));
  if (!cross.empty()) out.push_back(statsOf("cross", cross));
  return out;
}

GroupStats ResultSummary::overall() const { return statsOf("all", results_); }

std::string ResultSummary::markdown() const {
  std::ostringstream os;
  os << "ADD(-S): ADD-S for symmetric objects, ADD otherwise (the LineMOD rule); MSSD: BOP's maximum "
        "symmetry-aware surface distance. All at 0.1 diameter.\n\n";
  appendTable(os, "Per object", perObject());
  appendTable(os, "Per category", perCategory());
  appendTable(os, "Intra vs cross", perSplit());
  appendTable(os, "All", {overall()});
  return os.str();
}

std::string ResultSummary::csv() const {
  std::ostringstream os;
  os << "group_kind,name,images,found,add_01d,adds_01d,add_s_01d,auc_add,auc_adds,mssd_01d\n";
  appendCsv(os, "object", perObject());
  appendCsv(os, "category", perCategory());
  appendCsv(os, "split", perSplit());
  appendCsv(os, "all", {overall()});
  return os.str();
}

void ResultSummary::writeMarkdown(const std::string& path) const {
  io::writeFileAtomically(path, markdown());
}

void ResultSummary::writeCsv(const std::string& path) const { io::writeFileAtomically(path, csv()); }

}  // namespace pcl_gaml::eval
