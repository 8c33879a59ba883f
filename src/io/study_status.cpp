#include "snakesim/io/study_status.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace snakesim {

using ojson = nlohmann::ordered_json;

namespace {

// This machine's name ("" when it has none).
std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof name) != 0) return "";
  name[HOST_NAME_MAX] = '\0';
  return name;
}

// The kernel's id of this boot ("" when unknown): a pid from before a reboot names no process.
std::string bootId() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id;
}

// When process `pid` started, in clock ticks after boot (field 22 of
// /proc/PID/stat); -1 when it cannot be read.
long long processStartTicks(long pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string text;
  std::getline(in, text);
  // the name in parentheses may hold spaces: count the fields after its ')'
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(text.substr(close + 1));
  std::string f;
  for (int i = 3; i <= 22; ++i)
    if (!(fields >> f)) return -1;
  char* end = nullptr;
  const long long ticks = std::strtoll(f.c_str(), &end, 10);
  return *end == '\0' ? ticks : -1;
}

}  // namespace

ojson currentProcessJson() {
  return ojson{{"pid", static_cast<long>(::getpid())},
               {"host", hostName()},
               {"boot_id", bootId()},
               {"start_ticks", processStartTicks(static_cast<long>(::getpid()))}};
}

StudyStatus studyStatus(const ojson& study) {
  StudyStatus st;
  st.status = study.is_object() && study.contains("status") && study["status"].is_string()
                  ? study["status"].get<std::string>()
                  : "unknown";
  if (st.status != "running") return st;
  const ojson proc = study.value("process", ojson());
  if (!proc.is_object() || !proc.contains("pid") || !proc["pid"].is_number_integer()) {
    st.why = "study.json names no process (an older snakesim wrote it), so whether it still runs cannot be checked";
    return st;
  }
  const long pid = proc["pid"].get<long>();
  const std::string host = proc.value("host", "");
  const std::string where = fmt::format("its process {} on host {}", pid, host.empty() ? "?" : host);
  if (host.empty() || host != hostName()) {
    st.why = fmt::format("{}, which cannot be checked from host {}", where, hostName());
    return st;
  }
  const std::string boot = proc.value("boot_id", "");
  if (!boot.empty() && !bootId().empty() && boot != bootId()) {
    st.status = "interrupted";
    st.why = where + " is gone (the machine has restarted since)";
    return st;
  }
  // this very process: it is asking, so it no longer runs that study (a
  // study left running by an error, resumed in the same Python session)
  if (pid == static_cast<long>(::getpid()) && proc.value("start_ticks", -1LL) == processStartTicks(pid)) {
    st.status = "interrupted";
    st.why = where + " (this process) no longer runs it";
    return st;
  }
  if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
    st.status = "interrupted";
    st.why = where + " is gone";
    return st;
  }
  // the pid is alive: the same process only if it started when study.json says
  const long long ticks = proc.value("start_ticks", -1LL);
  const long long now = processStartTicks(pid);
  if (ticks >= 0 && now >= 0 && ticks != now) {
    st.status = "interrupted";
    st.why = where + " is gone (that pid is another process now)";
    return st;
  }
  st.alive = true;
  st.why = where + " is still running";
  return st;
}

}  // namespace snakesim
