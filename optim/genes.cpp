#include "adam/genes.hpp"

#include <stdexcept>

#include "adam/script.hpp"

namespace adam {
namespace {

std::string interval_text(const Interval& r) { return format_number(r.lo) + ":" + format_number(r.hi); }

std::string unit_suffix(const GeneInfo& g) { return *g.unit ? std::string(" ") + g.unit : std::string(); }

}  // namespace

const GeneInfo& gene_of(TunedParam p) {
  for (const GeneInfo& g : kGenes)
    if (g.tunable && g.param == p) return g;
  throw std::invalid_argument("unknown tuned parameter");
}

std::string gene_ranges_help(const GeneRanges& ranges) {
  std::string out;
  for (const GeneInfo& g : kGenes) {
    if (!g.range_name || (&g != kGenes && detail::same_name((&g - 1)->range_name, g.range_name))) continue;
    out += std::string("\n  ") + g.range_name + "=" + interval_text(ranges.*(g.ga_field)) + unit_suffix(g) +
           " (script " + interval_text(g.script) + ")";
  }
  return out;
}

std::string tuned_param_names() {
  std::string out;
  for (const GeneInfo& g : kGenes)
    if (g.tunable) out += (out.empty() ? "" : ", ") + std::string(g.name);
  for (const GeneGroup& group : kGeneGroups) out += std::string(", ") + group.name;
  return out;
}

std::string tuned_params_help() {
  std::string out, aliases;
  for (const GeneInfo& g : kGenes) {
    if (!g.tunable) continue;
    const bool wraps = periodic(g.param);
    out += std::string("\n  ") + g.name + " [" + format_number(g.refine.lo) + ", " + format_number(g.refine.hi) +
           (wraps ? ")" : "]") + unit_suffix(g) + (wraps ? ", periodic" : "");
    if (g.param == TunedParam::Weight) out += ", each of the 14";
    if (g.alias)
      aliases += (aliases.empty() ? "" : ", ") + std::string(g.alias) + " (" + g.name + ")";
  }
  for (const GeneGroup& group : kGeneGroups)
    out += std::string("\n  ") + group.name + " = " + group.members[0] + "," + group.members[1];
  return out + "\n  aliases: " + aliases;
}

}  // namespace adam
