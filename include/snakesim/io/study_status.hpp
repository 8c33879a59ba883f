#pragma once
/// Whether a study folder's study.json still describes a running study: the
/// process that runs a study is recorded while it runs, and a reader (the
/// study's own --resume, `snakesim report`) tells a study whose process is
/// gone (killed, crashed, rebooted) from one that still runs. In io/ so that
/// the report (io) and the study table (studies) share one rule.
#include <string>

#include <nlohmann/json.hpp>

namespace snakesim {

/// This process as study.json records it while a study runs: pid, host
/// (gethostname), boot_id (/proc/sys/kernel/random/boot_id) and start_ticks
/// (field 22 of /proc/PID/stat), so that a later reader can tell whether
/// that process is still the one running. Under MPI rank 0 writes it.
nlohmann::ordered_json currentProcessJson();

/// What study.json's status means now.
struct StudyStatus {
  /// study.json's "status", except that "running" reads "interrupted" when
  /// its process is gone: recorded on this host and its pid names no
  /// process (kill(pid, 0) fails with ESRCH), or another process (another
  /// start time), or the machine has restarted since (another boot id). On
  /// another host, or without a recorded process, "running" stays (it cannot
  /// be checked) and `why` says so. The asking process itself counts as
  /// gone: it is asking, so it no longer runs that study (one left running
  /// by an error and resumed in the same Python session).
  std::string status;
  std::string why;     ///< one clause for messages ("its process 123 on host h is gone"); "" when status is as written
  bool alive = false;  ///< status "running" and its process is alive on this host
};
/// The status of a study from its study.json (as parsed).
StudyStatus studyStatus(const nlohmann::ordered_json& study_json);

}  // namespace snakesim
