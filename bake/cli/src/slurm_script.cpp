// The sbatch script of a sharded scene bake (slurm_script.h).
#include "slurm_script.h"

#include <cctype>
#include <sstream>

namespace penumbra::cli {
namespace {

// sbatch reads "#SBATCH" lines as words split at white space, without shell quoting, and
// expands '%' patterns in --output: such characters would change what the line says.
bool lineSafe(const std::string& s) {
  for (char ch : s)
    if (std::isspace(static_cast<unsigned char>(ch)) || ch == '"' || ch == '\'' || ch == '\\' ||
        ch == '$' || ch == '%' || ch == '`' || static_cast<unsigned char>(ch) < 0x20)
      return false;
  return !s.empty();
}

// One argument for bash, single-quoted.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Slurm's time formats: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS, or UNLIMITED.
bool timeLimitValid(const std::string& t) {
  if (t == "UNLIMITED" || t == "infinite") return true;
  std::string rest = t;
  const std::size_t dash = t.find('-');
  if (dash != std::string::npos) {
    const std::string days = t.substr(0, dash);
    if (days.empty() || days.find_first_not_of("0123456789") != std::string::npos) return false;
    rest = t.substr(dash + 1);
  }
  int fields = 1;
  for (char ch : rest) {
    if (ch == ':')
      ++fields;
    else if (!std::isdigit(static_cast<unsigned char>(ch)))
      return false;
  }
  if (rest.empty() || rest.front() == ':' || rest.back() == ':' ||
      rest.find("::") != std::string::npos)
    return false;
  return fields <= 3;
}

}  // namespace

std::string arraySpec(const std::vector<int>& tasks) {
  std::string s;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(tasks[i]);
    if (j > i) s += "-" + std::to_string(tasks[j]);
    i = j + 1;
  }
  return s;
}

std::string shardLogPath(const std::string& outDir, int index) {
  return outDir + "/shards/logs/shard-" + std::to_string(index) + ".log";
}

core::Expected<std::string> sbatchScript(const SlurmJobSpec& spec) {
  for (const auto& [what, value] :
       {std::pair<const char*, std::string>{"-o", spec.outDir}, {"--job-name", spec.jobName}})
    if (!lineSafe(value))
      return core::Status::usage(std::string(what) + " " + value +
                                 ": an #SBATCH line cannot carry white space, quotes, '$' or '%'");
  if (!spec.partition.empty() && !lineSafe(spec.partition))
    return core::Status::usage("--partition " + spec.partition + ": not a partition name");
  if (!spec.timeLimit.empty() && !timeLimitValid(spec.timeLimit))
    return core::Status::usage("--time " + spec.timeLimit +
                               ": expected MINUTES, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS");
  if (spec.tasks.empty()) return core::Status::internal("sbatch script without tasks");
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# penumbra-bake scene, sharded: one array task per shard of " << spec.shards
    << " (docs/DISTRIBUTED.md).\n"
    << "#SBATCH --job-name=" << spec.jobName << "\n"
    << "#SBATCH --array=" << arraySpec(spec.tasks) << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << spec.cpusPerTask << "\n";
  if (!spec.partition.empty()) s << "#SBATCH --partition=" << spec.partition << "\n";
  if (!spec.timeLimit.empty()) s << "#SBATCH --time=" << spec.timeLimit << "\n";
  s << "#SBATCH --output=" << spec.outDir << "/shards/logs/shard-%a.log\n"
    << "set -u\n"
    << "out=" << quote(spec.outDir) << "\n"
    << "# The driver wrote this file before submitting: a node that cannot see it does not share\n"
    << "# the output directory's file system.\n"
    << "if [ ! -e \"$out/shards/submit-" << spec.token << "\" ]; then\n"
    << "  echo \"penumbra-bake: $out is not the driver's output directory on $(hostname): it must"
       " be on a file system every node shares\" >&2\n"
    << "  exit 2\n"
    << "fi\n"
    << "exec " << quote(spec.tool) << " scene " << quote(spec.scene) << " -o \"$out\" --shard "
    << "\"${SLURM_ARRAY_TASK_ID}/" << spec.shards << "\" --threads \"${SLURM_CPUS_PER_TASK:-"
    << spec.cpusPerTask << "}\"" << (spec.force ? " --force" : "") << "\n";
  return s.str();
}

}  // namespace penumbra::cli
